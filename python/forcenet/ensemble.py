"""The tables of an ensemble (``compress-demo --realizations R --analyze``,
docs/ensembles.md) as NumPy columns."""

import os

from . import _core
from ._tables import Table

# The files the analysis makes, without their .csv: write_ensemble_tables's,
# then those written only when there is something to say (the refined rho_J,
# the realizations the DEM stopped: compress-demo --keep-stopped).
TABLES = ("stages", "thresholds", "pdf", "transitions", "diagram_example", "refine", "stopped")


def load(out_dir):
    """Reads OUT_DIR/tables/*.csv into a dict {name: Table}: numeric columns as
    float64 (NaN where a field is empty, e.g. a standard error over one
    realization), text columns (preset, law, bin) as str arrays. Tables the
    analysis did not write are left out; no table at all is a ValueError."""
    folder = os.path.join(os.fspath(out_dir), "tables")
    if not os.path.isdir(folder):
        raise ValueError("{}: no tables folder (run compress-demo --analyze first)".format(folder))
    out = {}
    for name in TABLES:
        path = os.path.join(folder, name + ".csv")
        if os.path.exists(path):
            out[name] = Table(_core._read_table(path))
    if not out:
        raise ValueError("{}: holds none of {}".format(folder, ", ".join(t + ".csv" for t in TABLES)))
    return out


def read_table(path):
    """One CSV table of forcenet's (e.g. a run's stages.csv) as a Table."""
    return Table(_core._read_table(os.fspath(path)))
