#!/usr/bin/python3
"""Largest pair and wall overlaps in the snapshots of compress-demo runs.

For every stage-NNN.positions of each run directory given, prints the largest
particle-particle overlap (of r_i + r_j) and the largest particle-wall overlap
(of the particle's diameter 2 r_i, the measure the DEM's blow-up check uses),
naming the particles, the walls and whether the particle touches two walls
(sits in a corner). The walls are placed from the run's box_side (run.txt)
and the stage's rho (stages.csv): the grid start's box is [0, L0]^2 with
L0 = ceil(sqrt(n)) * max(box_side / ceil(sqrt(n)), 1.01 d_large)
(dem/src/packing.cpp), and all four walls move in at the same speed, so the
side is sqrt(disk area / rho), centred on L0 / 2. 2D runs with the grid start
only (the default).

Usage: /usr/bin/python3 scripts/diagnose/snapshot_overlaps.py RUN_DIR... [--last N]
  --last N   only the last N stages of each run (default: all)
"""
import csv
import math
import os
import sys

import numpy as np


def read_run_txt(run):
    out = {}
    with open(os.path.join(run, "run.txt")) as f:
        for line in f:
            if " = " in line:
                k, v = line.rstrip("\n").split(" = ", 1)
                out[k] = v
    return out


def stage_rhos(run):
    with open(os.path.join(run, "stages.csv")) as f:
        return {int(r["stage"]): float(r["rho"]) for r in csv.DictReader(f)}


def box_walls(params, r, rho):
    """The walls (lo, hi, the same on both axes) of a 2D grid-start run at packing fraction rho."""
    n_side = math.ceil(math.sqrt(len(r)) - 1e-9)
    box0 = n_side * max(float(params["box_side"]) / n_side, 2 * r.max() * 1.01)
    side = math.sqrt(np.sum(math.pi * r * r) / rho)
    lo = 0.5 * (box0 - side)
    return lo, lo + side


def analyse(run, last):
    params = read_run_txt(run)
    if params.get("preset", "").startswith("3d"):
        sys.exit("snapshot_overlaps.py: %s: a 3D run (preset %s); this tool places the walls of 2D grid-start runs only"
                 % (run, params["preset"]))
    rhos = stage_rhos(run)
    stages = sorted(s for s in rhos if os.path.exists(os.path.join(run, "stage-%03d.positions" % s)))
    if last:
        stages = stages[-last:]
    for s in stages:
        data = np.loadtxt(os.path.join(run, "stage-%03d.positions" % s), comments="#")
        ids, x, y, r = data[:, 0].astype(int), data[:, 1], data[:, 2], data[:, 3]
        lo, hi = box_walls(params, r, rhos[s])
        # Pairs: all of them (500 disks: 125k pairs, cheap enough).
        dx = x[:, None] - x[None, :]
        dy = y[:, None] - y[None, :]
        dij = r[:, None] + r[None, :]
        frac = (dij - np.sqrt(dx * dx + dy * dy)) / dij
        np.fill_diagonal(frac, -1)
        k = np.unravel_index(np.argmax(frac), frac.shape)
        touching = frac > 0
        mean_pair = frac[touching].mean() if touching.any() else 0.0
        # Walls: overlap r - distance, as a fraction of 2r.
        walls = {"x-": x - lo, "x+": hi - x, "y-": y - lo, "y+": hi - y}
        wfrac = {w: (r - d) / (2 * r) for w, d in walls.items()}
        best_w, best_p, best_v = None, -1, -1.0
        for w, fr in wfrac.items():
            p = int(np.argmax(fr))
            if fr[p] > best_v:
                best_w, best_p, best_v = w, p, fr[p]
        touched = [w for w in wfrac if wfrac[w][best_p] > 0]
        n_corner = sum(1 for p in range(len(r)) if sum(1 for w in wfrac if wfrac[w][p] > 0) >= 2)
        print("%s stage %3d rho %.4f  pair max %.4f (%d-%d, mean %.4f)  wall max %.4f (%s, particle %d r %.3f at "
              "%.2f,%.2f; touches %s)  corner particles %d"
              % (run, s, rhos[s], frac[k], ids[k[0]], ids[k[1]], mean_pair, best_v, best_w, ids[best_p], r[best_p],
                 x[best_p] - lo, y[best_p] - lo, "+".join(touched), n_corner))


def main(argv):
    last = 0
    runs = []
    it = iter(argv)
    for a in it:
        if a == "--last":
            last = int(next(it))
        elif a.startswith("-"):
            sys.stderr.write("snapshot_overlaps.py: unknown option %s\n" % a)
            return 2
        else:
            runs.append(a)
    if not runs:
        sys.stderr.write(__doc__)
        return 2
    for run in runs:
        for f in ("run.txt", "stages.csv"):
            if not os.path.exists(os.path.join(run, f)):
                sys.stderr.write("snapshot_overlaps.py: %s: no %s\n" % (run, f))
                return 2
        analyse(run, last)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
