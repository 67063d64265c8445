"""The scripts of examples/python run headless (matplotlib's Agg backend) and
draw what they say."""

import os
import subprocess
import sys

import forcenet
from conftest import SOURCE
from test_core import write_dump

EXAMPLES = SOURCE / "examples" / "python"


def run(script, *args, cwd):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], env=env, cwd=str(cwd),
                          check=True, stdout=subprocess.PIPE, universal_newlines=True).stdout


def is_png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_b1_series(tmp_path):
    # A dump series: one lattice whose forces change with time.
    i, j, f = forcenet.testing.triangular_lattice(12, seed=5)
    frames = [(1000 * s, i + 1, j + 1, f ** (1 + 0.5 * s)) for s in range(4)]
    write_dump(tmp_path / "run.local", frames)
    out = run("b1_series.py", tmp_path / "run.local", "--dt", 0.5, "-o", tmp_path / "b1.png", cwd=tmp_path)
    rows = [line.split(",") for line in out.split()]
    assert [float(t) for t, _ in rows] == [0, 500, 1000, 1500]
    # B1/N from the package for the first frame, computed here independently of the script.
    net = forcenet.ContactNetwork(i + 1, j + 1, f)
    want = forcenet.betti(forcenet.persistence(net), [0])[0, 1] / net.n_particles
    assert abs(float(rows[0][1]) - want) <= 1e-5 * want
    assert is_png(tmp_path / "b1.png")


def test_diagram_bins(tmp_path):
    out = run("diagram_bins.py", "-o", tmp_path / "d.png", cwd=tmp_path)
    r = forcenet.persistence(forcenet.read(SOURCE / "examples" / "packing2d-rho085.contacts"))
    assert out.strip() == str(forcenet.bins(r))
    assert is_png(tmp_path / "d.png")


def test_dem_b0_rho(tmp_path):
    if not forcenet._core.with_dem:
        return
    out = run("dem_b0_rho.py", "--seed", 2, "--rho-max", 0.78, "--relax-window", 2000, "-o", tmp_path / "b0.png",
              cwd=tmp_path)
    assert out.count("stage") >= 5
    assert is_png(tmp_path / "b0.png")


def test_readme_python_block(tmp_path):
    # The README's Python example runs as written (from the repository root, as the README
    # says), apart from the DEM loop's end, shortened to keep the test quick; its numbers
    # agree with the C++ command line.
    text = (SOURCE / "README.md").read_text()
    start = text.index("## Using it from Python")
    block = text[text.index("```python\n", start) + len("```python\n"):text.index("```\n", text.index("```python\n", start))]
    assert "forcenet.dem.compress" in block and "rho_max=0.8" in block
    block = block.replace("rho_max=0.8", "rho_max=0.56")
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, "-c", block], env=env, cwd=str(SOURCE), check=True,
                         stdout=subprocess.PIPE, universal_newlines=True).stdout
    # bins and total persistence of the rho = 0.85 packing, as the pd-tool summary prints them
    assert "{'rough': 79, 'weak': 5, 'medium': 261, 'strong': 30}" in out
    assert "160.54" in out and "848.59" in out
    stages = [line for line in out.splitlines() if line.startswith("0.5")]
    assert len(stages) == 4, out  # rho 0.50, 0.52, 0.54, 0.56
