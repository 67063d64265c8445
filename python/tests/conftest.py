"""Shared fixtures of the forcenet pytest suite. ctest (python/CMakeLists.txt)
sets PYTHONPATH to <build>/python and names the CLI binaries it built."""

import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("FORCENET_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("FORCENET_BINARY_DIR", SOURCE / "build" / "ci"))

# The networks shipped with the repository (examples/, tests/data/).
EXAMPLES = [
    SOURCE / "examples" / "packing2d-rho080.contacts",
    SOURCE / "examples" / "packing2d-rho085.contacts",
    SOURCE / "examples" / "packing3d-rho064.contacts",
    SOURCE / "tests" / "data" / "small2d.contacts",
]


def tool(name):
    path = os.environ.get("FORCENET_" + name.upper().replace("-", "_"))
    if not path or not os.path.exists(path):
        pytest.skip("{} was not built (FORCENET_{} not set)".format(name, name.upper().replace("-", "_")))
    return path


def cli(name, *args, check=True):
    """Runs a forcenet program (tests only: the package never does) and returns
    its CompletedProcess (stdout and stderr as bytes)."""
    p = subprocess.run([tool(name), *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if check and p.returncode != 0:
        raise AssertionError("{} {} failed ({}): {}".format(name, " ".join(map(str, args)), p.returncode,
                                                           p.stderr.decode()))
    return p


@pytest.fixture(params=EXAMPLES, ids=lambda p: p.stem)
def example(request):
    return request.param
