"""forcenet: persistent homology of granular force networks.

NumPy arrays in, persistence diagrams and every measure of pd-tool out, computed
by the same C++ library (docs/python.md). Bad input raises ValueError with the
one-line message pd-tool prints for it.
"""

import numbers as _numbers
import os as _os

import numpy as _np

from . import _core
from ._core import ContactNetwork, Diagram, PersistenceResult, backends
from ._tables import Table

__version__ = _core.__version__  # the build's, from project(VERSION) in CMakeLists.txt

__all__ = [
    "ContactNetwork", "Diagram", "PersistenceResult", "Table", "backends",
    "read", "snapshots", "persistence", "betti", "total_persistence", "bins",
    "summary", "stats", "pdf", "distance", "locate", "contacts_text", "positions_text",
    "dem", "ensemble", "testing",
]

# Every default of the keywords below is the library's (forcenet::frontend::defaults).
_D = _core._defaults

# persistence()'s keywords and defaults: those a function passing them on to it accepts.
_FILTRATION_DEFAULTS = dict(normalize=_D["normalize"], rattlers=_D["rattlers"], three_cycles=_D["three_cycles"],
                            max_hom=None, max_simplex_dim=None, backend=_D["backend"], dim=None,
                            memory_budget=_D["memory_budget"])

# "Not given", for keywords whose use must be told from their default.
_UNSET = object()


def _unexpected(function, options, allowed=()):
    """TypeError naming the first keyword of `options` not in `allowed`, in
    Python's own words for its functions."""
    for key in options:
        if key not in allowed:
            raise TypeError("{}() got an unexpected keyword argument '{}'".format(function, key))


def _whole(value, name, minimum=None, maximum=None, none=False):
    """An int from a whole number (not a bool): ValueError naming the argument otherwise."""
    if value is None and none:
        return None
    if isinstance(value, _numbers.Integral) and not isinstance(value, bool):
        v = int(value)
    elif isinstance(value, _np.integer):
        v = int(value)
    else:
        raise ValueError("{}: expected a whole number, got {!r}".format(name, value))
    if minimum is not None and v < minimum:
        raise ValueError("{} must be a whole number >= {}, got {}".format(name, minimum, v))
    if maximum is not None and v > maximum:
        raise ValueError("{} must be a whole number <= {}, got {}".format(name, maximum, v))
    return v


def _real(value, name):
    """A float from a real number (not a bool, not a string): ValueError naming the argument otherwise."""
    if isinstance(value, (_numbers.Real, _np.floating, _np.integer)) and not isinstance(value, bool):
        return float(value)
    raise ValueError("{}: expected a number, got {!r}".format(name, value))


def _text(value, name):
    if isinstance(value, str):
        return value
    raise ValueError("{}: expected a string, got {!r}".format(name, value))


def _dim(dim):
    return 0 if dim is None else _whole(dim, "dim")


def _check_network(network, what="network"):
    if not isinstance(network, ContactNetwork):
        raise ValueError("{}: expected a forcenet.ContactNetwork, got {}".format(what, type(network).__name__))


def read(path, **options):
    """Reads one network from any input pd-tool reads: a contact file (with its
    .positions companion), a LAMMPS dump local file with one timestep (and its
    .atoms companion), a MercuryDPM .fstat file with one time step.

    Options, named as pd-tool's: positions, no_positions, atoms, dim,
    lammps_id1, lammps_id2, lammps_force, lammps_normal, lammps_tangential,
    lammps_wall ({"y-": "f_floor"} or ["y-=f_floor"]), fstat_wall ({"y-": -1}),
    fstat_normal ("total", "signed", "clip", "refuse"), fstat_noncontact ("drop",
    "keep"), columns (a contact table with a header: {"i": "a", "j": "b",
    "force": "fn"} or "i=a,j=b,force=fn"; read only).
    The result's ``meta`` dict holds label, step, time, packing_fraction, box.
    """
    _unexpected("read", options, _READ_OPTIONS)
    return _core._read(_os.fspath(path), options)


_READ_OPTIONS = ("positions", "no_positions", "atoms", "dim", "lammps_id1", "lammps_id2", "lammps_force",
                 "lammps_normal", "lammps_tangential", "lammps_wall", "fstat_wall", "fstat_normal",
                 "fstat_noncontact", "columns")


def snapshots(path, **options):
    """Iterates ``(step_or_time, network)`` over a series: a multi-timestep LAMMPS
    dump, a directory of contact files or of dumps, a .fstat file. The key is the
    step when the input has one, else the time, else the snapshot's index.
    Reads one snapshot at a time. Options as for read(), but columns (a table
    is one network: read it with read())."""
    _unexpected("snapshots", options, _READ_OPTIONS)
    return _core._Snapshots(_os.fspath(path), options)


def persistence(network, *, normalize=_D["normalize"], rattlers=_D["rattlers"], three_cycles=_D["three_cycles"],
                max_hom=None, max_simplex_dim=None, backend=_D["backend"], dim=None, memory_budget=_D["memory_budget"]):
    """Persistence diagrams of a network in the superlevel convention of
    docs/conventions.md (the options are pd-tool diagrams' own). The GIL is
    released while the library computes."""
    _check_network(network)
    return _core._persistence(network, _text(normalize, "normalize"), _text(rattlers, "rattlers"),
                              _text(three_cycles, "three_cycles"), _whole(max_hom, "max_hom", none=True),
                              _whole(max_simplex_dim, "max_simplex_dim", none=True), _text(backend, "backend"),
                              _dim(dim), str(memory_budget))


class _Given:
    """What a measure or distance was given, as a PersistenceResult: `single`
    when it was one diagram (a Diagram or an (n, 2) array), `arrays` when
    some of it came as arrays (the only case superlevel applies to), `made`
    when it holds given diagrams rather than forcenet's own result."""

    def __init__(self, result, single=False, arrays=False, made=False):
        self.result, self.single, self.arrays, self.made = result, single, arrays, made


def _given(x, options, superlevel, what):
    """Turns a PersistenceResult, a ContactNetwork (run through persistence with
    `options`), a Diagram, an (n, 2) array, or a list of Diagrams / arrays (H0,
    H1, ... in order) into a _Given."""
    up = True if superlevel is _UNSET else superlevel
    if isinstance(x, PersistenceResult):
        return _Given(x)
    if isinstance(x, ContactNetwork):
        return _Given(persistence(x, **options))
    if isinstance(x, Diagram):
        return _Given(_core._result_of([x]), single=True, made=True)
    if isinstance(x, _np.ndarray) and x.ndim == 2:
        return _Given(_core._result_of([_core._make_diagram(x, (), 0, up, what)]), single=True, arrays=True,
                      made=True)
    if isinstance(x, (list, tuple)):
        if not x:
            raise ValueError("{}: an empty list of diagrams".format(what))
        diagrams, arrays = [], False
        for k, d in enumerate(x):
            if isinstance(d, Diagram):
                diagrams.append(d)
            else:
                diagrams.append(_core._make_diagram(d, (), k, up, "{}[{}]".format(what, k)))
                arrays = True
        return _Given(_core._result_of(diagrams), arrays=arrays, made=True)
    raise ValueError("{}: expected a PersistenceResult, a ContactNetwork, a Diagram, an (n, 2) array of pairs or a "
                     "list of them, got {}".format(what, type(x).__name__))


def _check_superlevel(function, superlevel, given):
    if superlevel is _UNSET:
        return
    if not isinstance(superlevel, bool):
        raise ValueError("superlevel: expected True or False, got {!r}".format(superlevel))
    if not any(g.arrays for g in given):
        raise TypeError("{}(): superlevel has no effect here: it tells how arrays of (birth, death) rows are laid "
                        "out, and none was given".format(function))


def _measured(function, result, superlevel):
    g = _given(result, {}, superlevel, "result")
    _check_superlevel(function, superlevel, [g])
    return g


def betti(result, thresholds, *, superlevel=_UNSET):
    """Betti numbers at thresholds: an int64 array of shape (len(thresholds),
    max_hom + 1), column k is B_k; for a single diagram, a 1-D array.
    thresholds: numbers or pd-tool's 'START:STOP:STEP' (inclusive) or
    'T1,T2,...'. result: a PersistenceResult, a ContactNetwork, a Diagram, an
    (n, 2) array or a list of them (superlevel=False for ripser.py/persim's
    sublevel layout)."""
    g = _measured("betti", result, superlevel)
    b = _core._betti(g.result, thresholds)
    return b[:, 0] if g.single else b


def total_persistence(result, *, superlevel=_UNSET):
    """Sum of lifespans per dimension (essential classes count b - 0); a float
    for a single diagram. result: as for betti()."""
    g = _measured("total_persistence", result, superlevel)
    tp = _core._total_persistence(g.result)
    return float(tp[0]) if g.single else tp


def bins(result, hom_dim=None, *, rough_max_lifespan=_D["rough_max_lifespan"], medium_min_birth=_D["medium_min_birth"],
         strong_min_birth=_D["strong_min_birth"], superlevel=_UNSET):
    """The paper's bins of a diagram: a dict rough, weak, medium, strong.
    hom_dim picks the diagram of a result or list (default H0); a single
    diagram is binned as it is. result: as for betti()."""
    g = _measured("bins", result, superlevel)
    if g.single and hom_dim is not None:
        raise TypeError("bins(): hom_dim has no effect on a single diagram")
    k = 0 if hom_dim is None else _whole(hom_dim, "hom_dim", minimum=0)
    return _core._bins(g.result, k, _real(rough_max_lifespan, "rough_max_lifespan"),
                       _real(medium_min_birth, "medium_min_birth"), _real(strong_min_birth, "strong_min_birth"))


def summary(network, **options):
    """What ``pd-tool summary --format json`` reports, as a dict with the same keys
    (file: the network's meta label, or None for a network made from arrays)."""
    _check_network(network)
    _unexpected("summary", options, _FILTRATION_DEFAULTS)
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


def stats(network, thresholds=_D["thresholds"], *, walls=_D["walls"], normalize=_D["normalize"],
          rattlers=_D["rattlers"], dim=None):
    """The paper's network statistics at force thresholds: a Table whose columns
    are those of ``pd-tool stats`` (threshold, N, clusters, ..., Z, k2, phi_c)."""
    _check_network(network)
    return Table(_core._stats(network, thresholds, _text(walls, "walls"), _text(normalize, "normalize"),
                              _text(rattlers, "rattlers"), _dim(dim)))


def pdf(network, bins=_D["pdf_bins"], *, range=None, normalize=_D["normalize"], rattlers=_D["rattlers"], dim=None):
    """The force PDF: a Table bin_lo, bin_hi, count, density, as ``pd-tool pdf``.
    range: (lo, hi); default 0 to the largest force."""
    _check_network(network)
    if not isinstance(bins, (_numbers.Integral, _np.integer)) or isinstance(bins, bool) or bins < 1:
        raise ValueError("bins must be a whole number >= 1, got {!r}".format(bins))
    if range is not None:
        try:
            lo, hi = range
        except (TypeError, ValueError):
            raise ValueError("range: expected (lo, hi), got {!r}".format(range)) from None
        range = (_real(lo, "range"), _real(hi, "range"))
    return Table(_core._pdf(network, int(bins), range, _text(normalize, "normalize"), _text(rattlers, "rattlers"),
                            _dim(dim)))


def distance(a, b, *, metric=_D["metric"], p=_D["p"], hom_dim=None, essential=_D["essential"], superlevel=_UNSET,
             **options):
    """Bottleneck or Wasserstein (W_p) distance between two networks, results,
    diagrams or lists of diagrams (a Diagram, an (n, 2) array, or a list of
    them: H0, H1, ... in order; superlevel=False reads arrays in the sublevel
    layout of ripser.py and persim). hom_dim=None gives one distance per
    dimension both sides have (a NumPy array), an int one float; two single
    diagrams give one float. Networks are first run through
    persistence(**options) (with max_hom set to hom_dim when that is given)."""
    _unexpected("distance", options, _FILTRATION_DEFAULTS)
    networks = [x for x in (a, b) if isinstance(x, ContactNetwork)]
    if options and not networks:
        raise TypeError("distance(): {} has no effect here: persistence options apply to networks, and neither a "
                        "nor b is one".format(next(iter(options))))
    hom = _whole(hom_dim, "hom_dim", minimum=0, none=True)
    if hom is not None and "max_hom" not in options:
        options = dict(options, max_hom=hom)
    ga = _given(a, options, superlevel, "a")
    gb = _given(b, options, superlevel, "b")
    _check_superlevel("distance", superlevel, [ga, gb])
    if ga.single != gb.single:
        raise ValueError("{}: a single diagram is compared with a single diagram; the other is a result or a list of "
                         "diagrams".format("a" if ga.single else "b"))
    if ga.single and hom is not None:
        raise TypeError("distance(): hom_dim has no effect on two single diagrams")
    got = _core._distance(ga.result, gb.result, _text(metric, "metric"), _real(p, "p"), 0 if ga.single else hom,
                          _text(essential, "essential"), not (ga.made or gb.made))
    return got


def locate(network, hom_dim, *, point=None, top=None, normalize=_D["normalize"], rattlers=_D["rattlers"],
           three_cycles=_D["three_cycles"], dim=None):
    """The particles (original ids) behind diagram points, as ``pd-tool locate``:
    a dict with 'points', each with index, birth, death, essential, persistence
    and, for H0, cluster_at_birth and cluster_before_death, for H1, cycle.
    point: an index or a list of indices (finite pairs first, then essential
    classes, as diagrams lists them); top: the N most persistent points."""
    _check_network(network)
    if point is not None:
        if isinstance(point, (_numbers.Integral, _np.integer)):
            point = [point]
        try:
            point = [_whole(x, "point") for x in point]
        except TypeError:
            raise ValueError("point: expected an index or a list of indices, got {!r}".format(point)) from None
        if any(x < 0 for x in point):
            raise ValueError("point: indices are non-negative")
    if top is not None:
        top = _whole(top, "top", minimum=1)
    return _core._locate(network, _whole(hom_dim, "hom_dim"), point, int(top or 0), _text(normalize, "normalize"),
                         _text(rattlers, "rattlers"), _text(three_cycles, "three_cycles"), _dim(dim))


def contacts_text(network, provenance=""):
    """The network in forcenet's plain contact format (docs/formats.md), as bytes."""
    _check_network(network)
    return _core._contacts_text(network, provenance)


def positions_text(network, provenance=""):
    """The network's positions file (docs/formats.md), as bytes."""
    _check_network(network)
    return _core._positions_text(network, provenance)


from . import dem, ensemble, testing  # noqa: E402  (they use the names above)
