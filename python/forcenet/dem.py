"""The built-in DEM from Python: compress-demo's protocol one stage at a time."""

import os

from . import _core
from . import _whole, _real, _text

# compress-demo's options that compress() takes as keywords.
_OVERRIDES = ("integrator", "dt", "restitution", "mu", "relax_window", "rho_max", "mean_force_cap", "damping_limit",
              "threads", "refine_step", "spring_at_cap", "slip_velocity", "wall_material")
# The readings of the contact law (docs/dem.md, "Readings of the contact law"), each with its values (default first).
_READINGS = {"spring_at_cap": ("rescale", "none", "lammps"), "slip_velocity": ("full", "translational"),
             "wall_material": ("particle", "plexiglass")}


class Stage:
    """One relaxed stage of the compression protocol.

    Attributes: stage, target_rho, rho, Z, mean_force, pressure, kinetic_energy,
    ke_mean, ke_std, contacts, wall_contacts, compression_steps, relaxation_steps,
    total_steps, relax_windows, relaxed, wall_seconds, last; betti and
    total_persistence (per dimension at threshold 0, as compress-demo's table, or
    None with topology=False); provenance (the header line of its files); network
    (a ContactNetwork with positions and radii, in simulation units);
    refinement: on the last stage of a run with refine_step, where it jammed
    (a dict: step, bracketed, note, stages and bracket (the steepest stage pair
    and its rho), Z, z_half, refined (lo, hi) and rho_J from the probes, fine
    and fine_rho_J from the steps (None where there is none), sub_stages, one
    dict each); None otherwise.
    """

    def __init__(self, values):
        self.__dict__.update(values)

    def contacts_text(self):
        """The bytes compress-demo writes to stage-NNN.contacts."""
        return _core._contacts_text(self.network, self.provenance)

    def positions_text(self):
        """The bytes compress-demo writes to stage-NNN.positions."""
        return _core._positions_text(self.network, self.provenance)

    def __repr__(self):
        return "<forcenet.dem.Stage {}: rho {:.4f}, Z {:.3f}, <F> {:.4g}>".format(
            self.stage, self.rho, self.Z, self.mean_force)


def compress(preset="2d-hertz", size="small", seed=1, *, progress=None, out_dir=None, topology=True, **overrides):
    """Iterates the stages of compress-demo's protocol with the same arguments:
    ``compress(preset, size, seed, rho_max=0.84, relax_window=2000)`` follows the
    trajectory of ``compress-demo --preset ... --size ... --seed ... --rho-max 0.84
    --relax-window 2000`` byte for byte.

    overrides (compress-demo's options): integrator, dt, restitution, mu,
    relax_window, rho_max, mean_force_cap, damping_limit, threads, refine_step,
    and the readings of the contact law spring_at_cap ("rescale", the default,
    "none" or "lammps"), slip_velocity ("full" or "translational") and
    wall_material ("particle" or "plexiglass"): compress-demo's
    --spring-at-cap, --slip-velocity and --wall-material.
    refine_step: after the last stage, locate the jamming jump to this step in
    rho with measurement-only sub-stages (compress-demo --refine-step; 0, the
    default, off); the last Stage's refinement holds the result and out_dir
    gets refine.csv.
    threads: threads stepping this one simulation (compress-demo --threads,
    1 to 256); the stages are bit-identical whatever the count.
    out_dir: also write compress-demo's files there (run.txt, stage-NNN.contacts
    and .positions, stages.csv, checkpoint.bin), each whole or not at all.
    topology: compute B_k and TP_k at 0 of every stage, as compress-demo does
    unless --no-topology.
    progress: called with each Stage before it is yielded.

    Each stage runs in C++ without the GIL. Ctrl-C raises KeyboardInterrupt when
    the running stage ends, after its files are complete (a stage of the small
    presets takes seconds; nothing is ever half-written).
    """
    if not _core.with_dem:
        raise RuntimeError("forcenet was built without the DEM (FORCENET_WITH_DEM=OFF)")
    for key in overrides:
        if key not in _OVERRIDES:
            raise TypeError("compress() got an unexpected keyword argument '{}'".format(key))
    checked = {}
    for key, value in overrides.items():
        if value is None:
            continue
        if key == "integrator":
            checked[key] = _text(value, key)
        elif key in _READINGS:
            text = _text(value, key)
            if text not in _READINGS[key]:
                raise ValueError("{}: '{}' is not one of {}".format(key, text, ", ".join(_READINGS[key])))
            checked[key] = text
        elif key == "relax_window":
            checked[key] = _whole(value, key, minimum=1)
        elif key == "threads":
            checked[key] = _whole(value, key, minimum=1, maximum=256)
        else:
            checked[key] = _real(value, key)
    seed = _whole(seed, "seed", minimum=0, maximum=2**64 - 1)
    if progress is not None and not callable(progress):
        raise ValueError("progress: expected a function of one Stage, got {!r}".format(progress))
    if not isinstance(topology, bool):
        raise ValueError("topology: expected True or False, got {!r}".format(topology))
    # Built here, not in the generator, so that bad arguments fail at the call.
    run = _core._Compression(_text(preset, "preset"), _text(size, "size"), seed, checked, topology,
                             None if out_dir is None else os.fspath(out_dir))

    def stages():
        while not run.done():
            stage = Stage(run.next())
            if progress is not None:
                progress(stage)
            yield stage

    return stages()
