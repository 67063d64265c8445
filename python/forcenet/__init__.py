"""forcenet: persistent homology of granular force networks.

NumPy arrays in, persistence diagrams and every measure of pd-tool out, computed
by the same C++ library (docs/python.md). Bad input raises ValueError with the
one-line message pd-tool prints for it.
"""

import numbers

import numpy as _np

from . import _core
from ._core import ContactNetwork, Diagram, PersistenceResult, backends
from ._tables import Table

__version__ = "0.1.0"

__all__ = [
    "ContactNetwork", "Diagram", "PersistenceResult", "Table", "backends",
    "read", "snapshots", "persistence", "betti", "total_persistence", "bins",
    "summary", "stats", "pdf", "distance", "locate", "contacts_text", "positions_text",
    "dem", "ensemble", "testing",
]

_FILTRATION_DEFAULTS = dict(normalize="mean", rattlers="remove", three_cycles="fill", max_hom=None,
                            max_simplex_dim=None, backend="native", dim=None, memory_budget="8G")


def _dim(dim):
    return 0 if dim is None else int(dim)


def _check_network(network, what="network"):
    if not isinstance(network, ContactNetwork):
        raise ValueError("{}: expected a forcenet.ContactNetwork, got {}".format(what, type(network).__name__))


def read(path, **options):
    """Reads one network from any input pd-tool reads: a contact file (with its
    .positions companion), a LAMMPS dump local file with one timestep (and its
    .atoms companion), a MercuryDPM .fstat file with one time step.

    Options, named as pd-tool's: positions, no_positions, atoms, dim,
    lammps_id1, lammps_id2, lammps_force, lammps_normal, lammps_tangential,
    lammps_wall ({"y-": "f_floor"} or ["y-=f_floor"]), fstat_wall ({"y-": -1}).
    The result's ``meta`` dict holds label, step, time, packing_fraction, box.
    """
    return _core._read(str(path), options)


def snapshots(path, **options):
    """Iterates ``(step_or_time, network)`` over a series: a multi-timestep LAMMPS
    dump, a directory of contact files or of dumps, a .fstat file. The key is the
    step when the input has one, else the time, else the snapshot's index.
    Reads one snapshot at a time. Options as for read()."""
    return _core._Snapshots(str(path), options)


def persistence(network, *, normalize="mean", rattlers="remove", three_cycles="fill", max_hom=None,
                max_simplex_dim=None, backend="native", dim=None, memory_budget="8G"):
    """Persistence diagrams of a network in the superlevel convention of
    docs/conventions.md (the options are pd-tool diagrams' own). The GIL is
    released while the library computes."""
    _check_network(network)
    return _core._persistence(network, normalize, rattlers, three_cycles, max_hom, max_simplex_dim, backend,
                              _dim(dim), str(memory_budget))


def _result(x, options, what):
    if isinstance(x, PersistenceResult):
        if options:
            raise ValueError("{}: persistence options apply to networks, not to a PersistenceResult".format(what))
        return x
    _check_network(x, what)
    return persistence(x, **options)


def betti(result, thresholds):
    """Betti numbers at thresholds: an int64 array of shape (len(thresholds),
    max_hom + 1), column k is B_k. thresholds: numbers or pd-tool's
    'START:STOP:STEP' (inclusive) or 'T1,T2,...'."""
    return _core._betti(_result(result, {}, "result"), thresholds)


def total_persistence(result):
    """Sum of lifespans per dimension (essential classes count b - 0)."""
    return _core._total_persistence(_result(result, {}, "result"))


def bins(result, hom_dim=0, *, rough_max_lifespan=0.1, medium_min_birth=1.0, strong_min_birth=2.5):
    """The paper's bins of a diagram (H0 by default): a dict rough, weak, medium, strong."""
    return _core._bins(_result(result, {}, "result"), int(hom_dim), float(rough_max_lifespan),
                       float(medium_min_birth), float(strong_min_birth))


def summary(network, **options):
    """What ``pd-tool summary --format json`` reports, as a dict with the same keys
    (file: the network's meta label, or None for a network made from arrays)."""
    _check_network(network)
    r = persistence(network, **options)
    kept = r.particles - r.rattlers_removed
    n = float(r.particles) if r.particles else 1.0
    b = bins(r, 0)
    out = {
        "format": "forcenet-summary",
        "version": 1,
        "file": (network.meta or {}).get("label"),
        "dim": r.dim,
        "backend": r.backend,
        "normalization": r.normalization,
        "particles": r.particles,
        "rattlers_removed": r.rattlers_removed,
        "contacts": r.contacts,
        "wall_contacts": r.wall_contacts,
        "mean_force": r.mean_force,
        "mean_contact_number": 2.0 * r.contacts / kept if kept else 0.0,
        "betti_at_0": [int(x) for x in betti(r, [0.0])[0]],
        "finite_pairs": [len(d.pairs) for d in r.diagrams],
        "essential": [len(d.essential) for d in r.diagrams],
        "total_persistence": [float(x) for x in total_persistence(r)],
    }
    bins_out = {name: b[name] for name in ("rough", "weak", "medium", "strong")}
    for name in ("rough", "weak", "medium", "strong"):
        bins_out[name + "_per_particle"] = b[name] / n
    out["b0_bins"] = bins_out
    return out


def stats(network, thresholds="0:3:0.05", *, walls="threshold", normalize="mean", rattlers="remove", dim=None):
    """The paper's network statistics at force thresholds: a Table whose columns
    are those of ``pd-tool stats`` (threshold, N, clusters, ..., Z, k2, phi_c)."""
    _check_network(network)
    return Table(_core._stats(network, thresholds, walls, normalize, rattlers, _dim(dim)))


def pdf(network, bins=50, *, range=None, normalize="mean", rattlers="remove", dim=None):
    """The force PDF: a Table bin_lo, bin_hi, count, density, as ``pd-tool pdf``.
    range: (lo, hi); default 0 to the largest force."""
    _check_network(network)
    if not isinstance(bins, numbers.Integral) or isinstance(bins, bool) or bins < 1:
        raise ValueError("bins must be a whole number >= 1, got {!r}".format(bins))
    if range is not None:
        lo, hi = range
        range = (float(lo), float(hi))
    return Table(_core._pdf(network, int(bins), range, normalize, rattlers, _dim(dim)))


def distance(a, b, *, metric="bottleneck", p=2, hom_dim=None, essential="match", **options):
    """Bottleneck or Wasserstein (W_p) distance between two networks or results.
    hom_dim=None gives one distance per dimension (a NumPy array), an int one
    float. Networks are first run through persistence(**options) (with max_hom
    set to hom_dim when that is given)."""
    if hom_dim is not None and not isinstance(a, PersistenceResult) and "max_hom" not in options:
        options = dict(options, max_hom=hom_dim)
    ra = _result(a, options if not isinstance(a, PersistenceResult) else {}, "a")
    rb = _result(b, options if not isinstance(b, PersistenceResult) else {}, "b")
    return _core._distance(ra, rb, metric, float(p), None if hom_dim is None else int(hom_dim), essential)


def locate(network, hom_dim, *, point=None, top=None, normalize="mean", rattlers="remove", three_cycles="fill",
           dim=None):
    """The particles (original ids) behind diagram points, as ``pd-tool locate``:
    a dict with 'points', each with index, birth, death, essential, persistence
    and, for H0, cluster_at_birth and cluster_before_death, for H1, cycle.
    point: an index or a list of indices (finite pairs first, then essential
    classes, as diagrams lists them); top: the N most persistent points."""
    _check_network(network)
    if point is not None:
        point = [int(point)] if isinstance(point, numbers.Integral) else [int(x) for x in point]
        if any(x < 0 for x in point):
            raise ValueError("point: indices are non-negative")
    if top is not None and (not isinstance(top, numbers.Integral) or top < 1):
        raise ValueError("top must be a whole number >= 1, got {!r}".format(top))
    return _core._locate(network, int(hom_dim), point, int(top or 0), normalize, rattlers, three_cycles, _dim(dim))


def contacts_text(network, provenance=""):
    """The network in forcenet's plain contact format (docs/formats.md), as bytes."""
    _check_network(network)
    return _core._contacts_text(network, provenance)


def positions_text(network, provenance=""):
    """The network's positions file (docs/formats.md), as bytes."""
    _check_network(network)
    return _core._positions_text(network, provenance)


from . import dem, ensemble, testing  # noqa: E402  (they use the names above)
