"""pd-tool, compress-demo and the Python package read a threshold spec with
one parser (forcenet::frontend::parse_thresholds): for the same spec they give
the same thresholds, or the same message after the option's name. The spec
rules that only compress-demo's ensemble tables add (increasing, at most 10000)
are checked separately."""

import csv
import io

import pytest

import forcenet

from conftest import SOURCE, cli, tool

NETWORK = SOURCE / "examples" / "packing2d-rho085.contacts"

VALID = ["0:1:0.25", "0:3:0.05", "0.5", "0.1,0.5,2", "1e-3,2.5", "0:0.2:0.05"]
INVALID = ["", "x", "0,x", "0:x:1", "1,,2", " 1", "+1", "0x10", "1e400", "0:1", "0:1:2:3", "1:0:0.1", "0:1:0",
           "0:1:-1", "0:inf:1", "-1", "0,-1", "nan", "inf", "0:1e9:1e-9"]
# Valid for pd-tool and Python; refused by compress-demo's own rules.
ENSEMBLE_ONLY = {"1,0.5": "thresholds must increase, got 0.5 after 1",
                 "1,1": "thresholds must increase, got 1 after 1",
                 "0:10000:1": "more than 10000 thresholds"}


def tail(message, option):
    """The message after the option's name: 'OPTION: ...' or 'OPTION SPEC: ...'."""
    assert message.startswith(option), (message, option)
    return message[len(option):]


def pd_tool(spec):
    """(thresholds, None) or (None, message after the option)."""
    p = cli("pd-tool", "stats", NETWORK, "--thresholds", spec, check=False)
    if p.returncode == 0:
        rows = list(csv.DictReader(io.StringIO(p.stdout.decode())))
        return [float(r["threshold"]) for r in rows], None
    assert p.returncode == 2, p.stderr
    lines = p.stderr.decode().splitlines()
    assert len(lines) == 1, lines
    return None, tail(lines[0][len("pd-tool: "):], "--thresholds")


def python(spec):
    network = forcenet.read(NETWORK)
    try:
        stats = forcenet.stats(network, spec)
        betti = forcenet.betti(forcenet.persistence(network), spec)
    except ValueError as e:
        return None, tail(str(e), "thresholds")
    assert len(betti) == len(stats["threshold"])
    return [float(t) for t in stats["threshold"]], None


# The ensemble's parameters: an analysis again must name the same ones.
RUN = ["--rho-max", "0.54", "--relax-window", "2000", "--realizations", "1"]


@pytest.fixture(scope="module")
def ensemble(tmp_path_factory):
    """A tiny ensemble (one realization, three stages) to analyse again with each spec."""
    tool("compress-demo")
    out = tmp_path_factory.mktemp("frontends") / "ens"
    cli("compress-demo", "--out-dir", out, *RUN, "--analyze", "--no-figures")
    return out


def compress_demo(out, spec):
    p = cli("compress-demo", "--out-dir", out, *RUN, "--analyze", "--no-figures", "--thresholds", spec, check=False)
    if p.returncode == 0:
        with open(out / "tables" / "thresholds.csv") as f:
            rows = list(csv.DictReader(f))
        stage = rows[0]["stage"]
        return [float(r["F_th"]) for r in rows if r["stage"] == stage], None
    assert p.returncode == 2, p.stderr
    lines = p.stderr.decode().splitlines()
    assert len(lines) == 1, lines
    return None, tail(lines[0][len("compress-demo: "):], "--thresholds")


@pytest.mark.parametrize("spec", VALID)
def test_valid_specs_give_the_same_thresholds(spec, ensemble):
    ours, error = pd_tool(spec)
    assert error is None, error
    assert ours
    assert python(spec) == (ours, None)
    theirs, error = compress_demo(ensemble, spec)
    assert error is None, error
    # thresholds.csv writes 10 significant digits.
    assert theirs == pytest.approx(ours, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("spec", INVALID)
def test_invalid_specs_give_the_same_message(spec, ensemble):
    _, message = pd_tool(spec)
    assert message, spec
    assert python(spec) == (None, message)
    assert compress_demo(ensemble, spec) == (None, message)


@pytest.mark.parametrize("spec", sorted(ENSEMBLE_ONLY))
def test_ensemble_rules_are_compress_demo_s_own(spec, ensemble):
    ours, error = pd_tool(spec)
    assert error is None and ours
    assert python(spec) == (ours, None)
    assert compress_demo(ensemble, spec) == (None, ": " + ENSEMBLE_ONLY[spec])


def test_numbers_follow_the_spec_rules():
    network = forcenet.read(NETWORK)
    with pytest.raises(ValueError, match=r"^thresholds: thresholds must be non-negative, got -1$"):
        forcenet.stats(network, [0.5, -1])
    with pytest.raises(ValueError, match=r"^thresholds: thresholds must be finite, got inf$"):
        forcenet.stats(network, [float("inf")])
