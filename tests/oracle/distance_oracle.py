#!/usr/bin/env python3
"""Independent check of `pd-tool distance` against python3-gudhi's Hera.

Random diagrams (continuous values, heavy ties, shared points, essential
classes with equal and with different counts) are written as forcenet
diagram JSON; pd-tool computes their pairwise matrices (--matrix, so one run
covers hundreds of pairs) for the bottleneck distance and W_1, W_2, W_3.5, with
essential classes matched (--essential match) and capped (--essential cap).
Each entry is compared with gudhi.hera.bottleneck_distance (delta = 1e-12)
and gudhi.hera.wasserstein_distance (internal_p = inf, delta = 1e-12: within
a factor 1 + 1e-12 of the optimum), |delta| <= 1e-9 * max(1, value).
GUDHI's own C++ bottleneck (gudhi.bottleneck_distance, e = 0) is reported
too: where it exceeds the exact value, forcenet must still agree with Hera.

Then the same for the real networks: every *.contacts file under
tests/data/ and examples/ (found at run time) gets its diagrams from pd-tool,
and each is compared with a copy whose points are moved a little (so the
essential counts agree and the distances are finite but not trivial) and
with the other real networks of the same dimension.

Usage: distance_oracle.py PD_TOOL SOURCE_DIR [WORK_DIR]
Exit status 0 when every distance agrees, 1 otherwise; 1 also when fewer
than SHIPPED_NETWORKS real networks are found, or fewer than
MIN_REAL_DISTANCES of their distances compared, so that a lost input or a
reader that fails on every file cannot leave the check green.
"""
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

import gudhi
import gudhi.hera

TOL = 1e-9
# Largest real comparison: points of both diagrams, as Hera receives them.
# Hera's and GUDHI's time bound it, not forcenet's: on the 9300 capped points
# of the 3D packing's H1 pair Hera's W_1 and W_2 at delta = 1e-12 take 5 and
# 15 s, GUDHI's exact bottleneck about 10 s.
MAX_POINTS = 4000
# tests/data/small2d.contacts and the three examples/*.contacts (2026-12-23).
SHIPPED_NETWORKS = 4
# The real-network distances compared with them (87 on 2026-12-23: 3 pairs
# above MAX_POINTS are left out). The inputs and MAX_POINTS are fixed, so the
# count is too: fewer means comparisons were lost.
MIN_REAL_DISTANCES = 87


def to_sublevel(pairs, essential, cap):
    """forcenet (b, d) with b > d -> Hera's (x, y) = (-b, -d); essential (-b, inf) or capped (-b, 0)."""
    points = [(-b, -d) for b, d in pairs]
    for b in essential:
        points.append((-b, 0.0) if cap else (-b, math.inf))
    return np.array(points, dtype=float).reshape(-1, 2)


def hera(x, y, metric, p):
    if metric == "bottleneck":
        # Hera's exact mode (delta = 0) crashed on tied diagrams here; a
        # relative error of 1e-12 is far inside the tolerance.
        return gudhi.hera.bottleneck_distance(x, y, 1e-12)
    return gudhi.hera.wasserstein_distance(x, y, order=p, internal_p=math.inf, delta=1e-12)


def expected(a, b, metric, p, cap):
    if not cap and len(a[1]) != len(b[1]):
        return math.inf
    if not cap and a[1] and (not a[0] or not b[0]):
        # Hera 3.7.1 crashes (segfault) when one diagram has essential points
        # but no finite point and the other has two or more finite points.
        # The two kinds are matched separately anyway: ask Hera for each part.
        fin = hera(to_sublevel(a[0], [], False), to_sublevel(b[0], [], False), metric, p)
        ess = hera(to_sublevel([], a[1], False), to_sublevel([], b[1], False), metric, p)
        return max(fin, ess) if metric == "bottleneck" else (fin ** p + ess ** p) ** (1 / p)
    return hera(to_sublevel(a[0], a[1], cap), to_sublevel(b[0], b[1], cap), metric, p)


def write_diagram(path, dim_diagrams):
    doc = {"format": "forcenet-diagrams", "version": 1, "normalization": "mean",
           "diagrams": [{"dim": k, "pairs": [[b, d] for b, d in pairs], "essential": list(ess)}
                        for k, (pairs, ess) in enumerate(dim_diagrams)]}
    with open(path, "w") as f:
        json.dump(doc, f)


def read_diagrams(path):
    with open(path) as f:
        doc = json.load(f)
    return [([tuple(p) for p in d["pairs"]], list(d["essential"])) for d in doc["diagrams"]]


def run_matrix(tool, files, dim, metric, p, cap):
    # --p only for W_p: pd-tool refuses an order for the bottleneck distance.
    order = ["--p", repr(p)] if metric == "wasserstein" else []
    args = [tool, "distance", "--matrix", "--hom-dim", str(dim), "--metric", metric] + order + [
        "--essential", "cap" if cap else "match"] + files
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    rows = [line.split(",") for line in out.strip().split("\n")][1:]
    return [[float(v) for v in row[1:]] for row in rows]


def random_diagram(rng, kind):
    n = int(rng.integers(0, 60))
    if kind == "ties":
        b = rng.integers(1, 9, n) * 0.5
        d = np.minimum(b - 0.5, rng.integers(0, 8, n) * 0.5)
    elif kind == "wide":
        b = 10 ** rng.uniform(-3, 2, n)
        d = b * rng.random(n)
    else:
        b = rng.exponential(1.0, n) + 0.05
        d = b * rng.random(n) ** 2
    keep = b > d
    pairs = list(zip(b[keep].tolist(), np.maximum(d[keep], 0).tolist()))
    essential = (rng.exponential(2.0, int(rng.integers(1, 4))) + 0.1).tolist()
    return pairs, essential


def compare(label, names, diagrams, matrix, metric, p, cap, failures, gudhi_overshoots):
    checked = 0
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            want = expected(diagrams[i], diagrams[j], metric, p, cap)
            got = matrix[i][j]
            ok = (math.isinf(want) and math.isinf(got)) or abs(got - want) <= TOL * max(1.0, abs(want))
            if not ok:
                failures.append(f"{label} {metric} p={p} cap={cap} {names[i]} vs {names[j]}: "
                                f"pd-tool {got!r}, hera {want!r}")
            if metric == "bottleneck" and not math.isinf(want):
                x = to_sublevel(diagrams[i][0], diagrams[i][1], cap)
                y = to_sublevel(diagrams[j][0], diagrams[j][1], cap)
                if gudhi.bottleneck_distance(x, y, 0) > want * (1 + 1e-12) + 1e-300:
                    gudhi_overshoots.append((label, names[i], names[j]))
            checked += 1
    return checked


CONFIGS = [("bottleneck", 2.0), ("wasserstein", 1.0), ("wasserstein", 2.0), ("wasserstein", 3.5)]


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    tool, source = sys.argv[1], sys.argv[2]
    work = sys.argv[3] if len(sys.argv) > 3 else None
    rng = np.random.default_rng(20261212)
    failures, overshoots = [], []
    checked = 0
    with tempfile.TemporaryDirectory(dir=work) as tmp:
        # --- random diagrams ---------------------------------------------
        for group, kind in enumerate(["smooth", "ties", "wide"]):
            names, diagrams = [], []
            for k in range(14):
                pairs, essential = random_diagram(rng, kind)
                if k % 7 == 3 and diagrams:  # shares most points with an earlier one
                    pairs = diagrams[-1][0][: max(0, len(diagrams[-1][0]) - 3)] + pairs[:2]
                if k % 2 == 0:  # same essential count as most others: finite matched distances
                    essential = essential[:1]
                path = os.path.join(tmp, f"random{group}_{k}.json")
                write_diagram(path, [(pairs, essential)])
                names.append(path)
                diagrams.append((pairs, essential))
            for metric, p in CONFIGS:
                for cap in (False, True):
                    matrix = run_matrix(tool, names, 0, metric, p, cap)
                    checked += compare(f"random/{kind}", names, diagrams, matrix, metric, p, cap,
                                       failures, overshoots)

        # --- real networks -------------------------------------------------
        random_checked = checked
        real = sorted(glob.glob(os.path.join(source, "tests", "data", "*.contacts")) +
                      glob.glob(os.path.join(source, "examples", "*.contacts")) +
                      glob.glob(os.path.join(source, "examples", "*", "*.contacts")))
        by_dim = {}
        for path in real:
            out = os.path.join(tmp, os.path.basename(path) + ".json")
            subprocess.run([tool, "diagrams", path, "-o", out], check=True)
            diagrams = read_diagrams(out)
            jittered = []
            for pairs, ess in diagrams:
                moved = []
                for b, d in pairs:
                    nb = b * (1 + 0.05 * rng.standard_normal())
                    nd = max(0.0, d * (1 + 0.05 * rng.standard_normal()))
                    if nb > nd:
                        moved.append((nb, nd))
                jittered.append((moved, [e * (1 + 0.02 * rng.standard_normal()) for e in ess]))
            jpath = out + ".jitter.json"
            write_diagram(jpath, jittered)
            by_dim.setdefault(len(diagrams), []).append((path, out, diagrams, jpath, jittered))
        # Hera's Wasserstein at 1e-12 takes seconds on a thousand points: the
        # real comparisons use three metrics and skip pairs above MAX_POINTS.
        # Matched essential classes cost Hera nothing (a sort), so they count
        # only when capped.
        skipped = 0
        for count, entries in by_dim.items():
            for k in range(count):
                for metric, p in CONFIGS[:3]:
                    for cap in (False, True):
                        def size(d):
                            return len(d[0]) + (len(d[1]) if cap else 0)
                        # each real network against its jittered copy
                        for path, out, diagrams, jpath, jittered in entries:
                            if size(diagrams[k]) + size(jittered[k]) > MAX_POINTS:
                                skipped += 1
                                continue
                            m = run_matrix(tool, [out, jpath], k, metric, p, cap)
                            checked += compare(f"real H{k}", [path, path + " (moved)"],
                                               [diagrams[k], jittered[k]], m, metric, p, cap, failures, overshoots)
                        # the real networks against each other (the small ones, at most 4)
                        chosen = [e for e in entries if size(e[2][k]) <= MAX_POINTS // 2][:4]
                        if len(chosen) > 1:
                            m = run_matrix(tool, [e[1] for e in chosen], k, metric, p, cap)
                            checked += compare(f"real H{k}", [e[0] for e in chosen], [e[2][k] for e in chosen],
                                               m, metric, p, cap, failures, overshoots)
        if skipped:
            print(f"distance oracle: {skipped} real comparisons above {MAX_POINTS} points skipped (Hera's time)")
        real_checked = checked - random_checked
        print(f"distance oracle: {len(real)} real networks, {real_checked} of their distances and "
              f"{random_checked} random ones compared with hera")
        if len(real) < SHIPPED_NETWORKS or real_checked < MIN_REAL_DISTANCES:
            failures.append(f"real networks: {len(real)} found (at least {SHIPPED_NETWORKS} are shipped), "
                            f"{real_checked} distances compared (at least {MIN_REAL_DISTANCES} expected)")
        if overshoots:
            print(f"note: gudhi.bottleneck_distance (GUDHI {gudhi.__version__}, e=0) exceeded the exact value "
                  f"on {len(overshoots)} pairs; forcenet agreed with hera on them")
    for f in failures[:20]:
        print("MISMATCH", f)
    print(f"{checked - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
