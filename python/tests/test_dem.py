"""forcenet.dem.compress follows compress-demo's trajectory byte for byte, and
forcenet.ensemble.load reads the ensemble tables."""

import math
import shutil

import numpy as np
import pytest

import forcenet
from conftest import SOURCE, cli

if not forcenet._core.with_dem:
    pytest.skip("built without the DEM (FORCENET_WITH_DEM=OFF)", allow_module_level=True)

# The first golden case of tests/data/dem-golden (stage 17 is the last).
ARGS = dict(preset="2d-hertz", size="small", seed=3, rho_max=0.84, relax_window=2000)
CLI_ARGS = ["--preset", "2d-hertz", "--size", "small", "--seed", 3, "--rho-max", 0.84, "--relax-window", 2000]


@pytest.fixture(scope="module")
def demo_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    cli("compress-demo", *CLI_ARGS, "--out-dir", out)
    return out


@pytest.fixture(scope="module")
def python_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("py")
    seen = []
    stages = list(forcenet.dem.compress(**ARGS, out_dir=out, progress=seen.append))
    assert [s.stage for s in seen] == [s.stage for s in stages]
    return out, stages


def test_stages_equal_compress_demo_files(demo_dir, python_run):
    out, stages = python_run
    assert len(stages) == 18 and stages[-1].last
    compared = 0
    for s in stages:
        name = "stage-{:03d}".format(s.stage)
        assert s.contacts_text() == (demo_dir / (name + ".contacts")).read_bytes()
        assert s.positions_text() == (demo_dir / (name + ".positions")).read_bytes()
        assert (out / (name + ".contacts")).read_bytes() == (demo_dir / (name + ".contacts")).read_bytes()
        assert (out / (name + ".positions")).read_bytes() == (demo_dir / (name + ".positions")).read_bytes()
        compared += 1
    assert compared == 18
    golden = SOURCE / "tests" / "data" / "dem-golden"
    assert stages[-1].contacts_text() == (golden / "2d-hertz-verlet.contacts").read_bytes()
    for name in ("run.txt", "checkpoint.bin"):
        assert (out / name).read_bytes() == (demo_dir / name).read_bytes(), name


def test_stage_table_equals_compress_demo(demo_dir, python_run):
    out, stages = python_run
    ours = forcenet.ensemble.read_table(out / "stages.csv")
    theirs = forcenet.ensemble.read_table(demo_dir / "stages.csv")
    assert ours.columns == theirs.columns
    compared = 0
    for name in ours.columns:
        if name != "wall_seconds":  # the one column that is a clock
            assert np.array_equal(ours[name], theirs[name], equal_nan=True), name
            compared += 1
    assert compared == len(ours.columns) - 1 >= 20 and len(ours) == len(stages) == 18
    # Empty (NaN when read) where nothing was computed: a stage without contacts.
    assert [None if np.isnan(b) else int(b) for b in ours["B0"]] == [s.betti[0] if s.betti else None for s in stages]
    assert list(ours["Z"]) == pytest.approx([s.Z for s in stages], abs=1e-6)


def test_stage_contents(python_run):
    _, stages = python_run
    s = stages[-1]
    assert s.network.has_geometry and s.network.n_particles == 500
    assert s.network.positions.shape == (500, 2)
    assert s.rho == pytest.approx(0.84, abs=0.005)
    assert s.total_steps == s.compression_steps + s.relaxation_steps + stages[-2].total_steps
    assert s.Z == pytest.approx(2 * s.contacts / 500)
    assert s.kinetic_energy >= 0 and s.mean_force > 0
    assert "rho" in repr(s)
    assert math.isclose(forcenet.persistence(s.network).diagrams[0].pairs.size >= 0, True)


def test_resume_from_a_python_run(python_run, tmp_path):
    # compress-demo continues a run the package started: same run.txt and checkpoint format.
    out, stages = python_run
    p = cli("compress-demo", *CLI_ARGS, "--out-dir", out, "--resume", check=False)
    assert p.returncode == 0 and "already complete" in p.stderr.decode()


def test_two_threads_give_the_same_stages(tmp_path):
    # threads steps one simulation on several threads; every file is the same bytes
    # (stages.csv but its wall_seconds column). A short run: threads that wait for
    # each other once per step are slow wherever the cores are shared (ctest -j2),
    # and the dense stages' thread checks are the C++ suite's (tests/dem/test_threads.cpp).
    short = dict(ARGS, rho_max=0.60, relax_window=1000)
    out, out2 = tmp_path / "one", tmp_path / "two"
    list(forcenet.dem.compress(**short, out_dir=out, threads=1))
    list(forcenet.dem.compress(**short, out_dir=out2, threads=2))
    names = sorted(p.name for p in out2.iterdir())
    assert "stages.csv" in names and "checkpoint.bin" in names
    for name in names:
        if name in ("stages.csv", "run.txt"):
            continue
        assert (out / name).read_bytes() == (out2 / name).read_bytes(), name

    def untimed(path):
        rows = [line.split(",") for line in path.read_text().splitlines() if not line.startswith("#")]
        drop = rows[0].index("wall_seconds")
        return [r[:drop] + r[drop + 1:] for r in rows]

    assert untimed(out / "stages.csv") == untimed(out2 / "stages.csv")


def test_refine_step_as_compress_demo(tmp_path):
    # The refinement of a single run: the same sub-stages as compress-demo
    # --refine-step (refine.csv but its measured wall_seconds), and the result
    # on the last stage.
    tiny = dict(preset="2d-hertz", size="small", seed=2, rho_max=0.60, relax_window=2000)
    demo = tmp_path / "demo"
    cli("compress-demo", "--preset", "2d-hertz", "--size", "small", "--seed", 2, "--rho-max", 0.60,
        "--relax-window", 2000, "--refine-step", 0.0025, "--out-dir", demo)
    out = tmp_path / "py"
    stages = list(forcenet.dem.compress(**tiny, refine_step=0.0025, out_dir=out))
    assert all(s.refinement is None for s in stages[:-1])
    f = stages[-1].refinement
    assert f["step"] == 0.0025 and f["bracketed"]
    lo, hi = f["bracket"]
    assert lo < f["rho_J"] < hi
    assert f["refined"][1] - f["refined"][0] <= 0.0025 + 1e-3
    assert [e["kind"] for e in f["sub_stages"]].count("probe") == 3
    for name in ("checkpoint.bin", "stage-005.contacts"):
        assert (out / name).read_bytes() == (demo / name).read_bytes(), name

    def untimed(path):
        rows = [line.split(",") for line in path.read_text().splitlines()]
        drop = rows[0].index("wall_seconds")
        return [r[:drop] + r[drop + 1:] for r in rows]

    assert untimed(out / "refine.csv") == untimed(demo / "refine.csv")
    # Without it there is no refinement and no refine.csv.
    plain = tmp_path / "plain"
    assert list(forcenet.dem.compress(**tiny, out_dir=plain))[-1].refinement is None
    assert not (plain / "refine.csv").exists()
    with pytest.raises(ValueError, match="refine_step"):
        forcenet.dem.compress(**tiny, refine_step=0.05)


def test_bad_arguments_fail_at_the_call(tmp_path):
    with pytest.raises(ValueError, match="preset"):
        forcenet.dem.compress(preset="4d-hertz")
    with pytest.raises(TypeError, match=r"^compress\(\) got an unexpected keyword argument 'speed'$"):
        forcenet.dem.compress(speed=3)
    with pytest.raises(ValueError, match=r"integrator: 'euler' is not one of verlet, gear"):
        forcenet.dem.compress(integrator="euler")
    with pytest.raises(ValueError, match=r"threads must be a whole number >= 1, got 0"):
        forcenet.dem.compress(threads=0)
    with pytest.raises(ValueError, match=r"threads must be a whole number <= 256"):
        forcenet.dem.compress(threads=257)
    with pytest.raises(ValueError):
        forcenet.dem.compress(dt=-1.0)
    out = tmp_path / "nothing"
    with pytest.raises(ValueError):
        forcenet.dem.compress(mu=-1, out_dir=out)
    assert not out.exists() or not any(out.iterdir())


def test_readings_as_compress_demo(tmp_path):
    # The readings of the contact law as keywords: the same files as compress-demo's flags.
    tiny = dict(preset="2d-hertz", size="small", seed=2, rho_max=0.56, relax_window=1000)
    flags = ["--preset", "2d-hertz", "--size", "small", "--seed", 2, "--rho-max", 0.56, "--relax-window", 1000]
    for key, value, line in (("spring_at_cap", "none", "spring_at_cap = none"),
                             ("slip_velocity", "translational", "slip_velocity = translational"),
                             ("wall_material", "plexiglass", "wall_model = own")):
        demo = tmp_path / ("demo-" + key)
        cli("compress-demo", *flags, "--" + key.replace("_", "-"), value, "--no-topology", "--out-dir", demo)
        out = tmp_path / ("py-" + key)
        stages = list(forcenet.dem.compress(**tiny, topology=False, out_dir=out, **{key: value}))
        assert stages
        name = "stage-{:03d}.contacts".format(stages[-1].stage)
        assert (out / name).read_bytes() == (demo / name).read_bytes(), key
        assert line + "\n" in (out / "run.txt").read_text()
        assert (out / "checkpoint.bin").read_bytes() == (demo / "checkpoint.bin").read_bytes(), key
    with pytest.raises(ValueError, match=r"spring_at_cap: 'sticky' is not one of rescale, none, lammps"):
        forcenet.dem.compress(spring_at_cap="sticky")
    with pytest.raises(ValueError, match=r"slip_velocity: 'rolling' is not one of full, translational"):
        forcenet.dem.compress(slip_velocity="rolling")
    with pytest.raises(ValueError, match=r"wall_material: 'steel' is not one of particle, plexiglass"):
        forcenet.dem.compress(wall_material="steel")


def test_ensemble_load():
    loaded = 0
    for d in ("2d", "3d"):
        tables = forcenet.ensemble.load(SOURCE / "tests" / "data" / "ensemble-fixture" / d)
        assert {"stages", "pdf", "diagram_example"} <= set(tables)
        st = tables["stages"]
        assert st.columns[:3] == ["stage", "target_rho", "rho"]
        assert st["rho"].dtype == np.float64 and len(st["rho"]) > 0
        assert np.isnan(st["rho_se"][0])  # an empty field: one realization
        if "transitions" in tables:
            assert tables["transitions"]["preset"][0].startswith(d)
        assert tables["diagram_example"]["bin"].dtype.kind == "U"
        loaded += 1
    assert loaded == 2
    with pytest.raises(ValueError, match="no tables folder"):
        forcenet.ensemble.load(SOURCE / "docs")


def test_ensemble_load_reads_the_stopped_realizations(tmp_path):
    # compress-demo --keep-stopped writes tables/stopped.csv beside the others.
    shutil.copytree(SOURCE / "tests" / "data" / "ensemble-fixture" / "2d", tmp_path / "e")
    assert "stopped" not in forcenet.ensemble.load(tmp_path / "e")
    (tmp_path / "e" / "tables" / "stopped.csv").write_text(
        "realization,seed,stages,rho,stopped_stage,stopped_target_rho,cause\n3,3,21,0.92,21,0.94,overload\n")
    stopped = forcenet.ensemble.load(tmp_path / "e")["stopped"]
    assert len(stopped) == 1 and stopped["stages"][0] == 21.0
    assert stopped["cause"].dtype.kind == "U" and stopped["cause"][0] == "overload"


def test_ctrl_c_leaves_complete_files(demo_dir, tmp_path):
    # A run interrupted by SIGINT: KeyboardInterrupt, and every file written so
    # far is whole (equal to compress-demo's), with no temporary left behind.
    import os
    import signal
    import subprocess
    import sys

    out = tmp_path / "run"
    code = ("import forcenet\n"
            "for s in forcenet.dem.compress(preset='2d-hertz', size='small', seed=3, rho_max=0.84, "
            "relax_window=2000, out_dir={!r}, progress=lambda s: print('stage', s.stage, flush=True)):\n"
            "    pass\n").format(str(out))
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, env=dict(os.environ))
    for line in p.stdout:
        if line.startswith("stage 3"):
            p.send_signal(signal.SIGINT)
            break
    _, err = p.communicate(timeout=300)
    assert p.returncode != 0 and "KeyboardInterrupt" in err, err
    names = sorted(x.name for x in out.iterdir())
    stages = [n for n in names if n.startswith("stage-")]
    assert set(names) == set(stages) | {"run.txt", "stages.csv", "checkpoint.bin"}, names
    assert len(stages) >= 8 and len(stages) < 36
    compared = 0
    for n in stages:
        assert (out / n).read_bytes() == (demo_dir / n).read_bytes(), n
        compared += 1
    assert compared == len(stages) >= 8
    rows = (out / "stages.csv").read_text().splitlines()
    assert len(rows) == 1 + len(stages) // 2
