"""cmake --install puts the package into site-packages under the prefix, and
it imports from there with nothing of the build tree around."""

import os
import re
import subprocess
import sys

from conftest import BINARY


def cache_value(name):
    text = (BINARY / "CMakeCache.txt").read_text()
    return re.search(r"^{}:[A-Z]+=(.*)$".format(name), text, re.M).group(1)


def test_cmake_install(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(BINARY), "--prefix", str(prefix), "--component", "python"],
                   check=True, stdout=subprocess.DEVNULL)
    site = prefix / cache_value("FORCENET_PYTHON_INSTALL_DIR")
    assert (site / "forcenet" / "__init__.py").exists()
    env = dict(os.environ, PYTHONPATH=str(site))
    code = ("import forcenet, sys; n = forcenet.ContactNetwork([0, 1, 2], [1, 2, 0], [1.0, 2.0, 3.0]);"
            "r = forcenet.persistence(n); print(forcenet.__file__); print(len(r.diagrams[1].essential))")
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=str(tmp_path), check=True,
                         stdout=subprocess.PIPE, universal_newlines=True).stdout.split()
    assert out[0].startswith(str(site))
    assert out[1] == "0"  # the triangle is filled
