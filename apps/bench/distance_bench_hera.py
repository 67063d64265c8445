#!/usr/bin/env python3
"""Baseline for distance_bench: times python3-gudhi on the same diagrams.

Usage: distance_bench_hera.py A.json B.json DIM CAP(0|1) REPEATS
Prints one line per method: NAME SECONDS VALUE (best of REPEATS), in CPU
seconds of this process (time.process_time): on a shared machine wall time
measures the other sessions as much as the method.
"""
import json
import math
import sys
import time

import numpy as np
import gudhi
import gudhi.hera


def load(path, dim, cap):
    with open(path) as f:
        d = json.load(f)["diagrams"][dim]
    pts = [(-b, -dd) for b, dd in d["pairs"]] + [(-b, 0.0 if cap else math.inf) for b in d["essential"]]
    return np.array(pts, dtype=float).reshape(-1, 2)


def best(fn, repeats):
    times, value = [], None
    for _ in range(repeats):
        t = time.process_time()
        value = fn()
        times.append(time.process_time() - t)
    return min(times), value


a, b, dim, cap, repeats = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1", int(sys.argv[5])
x, y = load(a, dim, cap), load(b, dim, cap)
for name, fn in [
    ("gudhi_bottleneck_e0", lambda: gudhi.bottleneck_distance(x, y, 0)),
    ("hera_bottleneck", lambda: gudhi.hera.bottleneck_distance(x, y, 1e-12)),
    ("hera_wasserstein_p1", lambda: gudhi.hera.wasserstein_distance(x, y, order=1, internal_p=math.inf, delta=1e-12)),
    ("hera_wasserstein_p2", lambda: gudhi.hera.wasserstein_distance(x, y, order=2, internal_p=math.inf, delta=1e-12)),
]:
    t, v = best(fn, repeats)
    print(f"{name} {t:.6f} {v!r}")
