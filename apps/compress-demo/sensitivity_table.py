#!/usr/bin/python3
"""The table of docs/sensitivity.md from docs/data/sensitivity/SETTING/.

Usage: sensitivity_table.py [DATA_DIR]   (default docs/data/sensitivity; run from the clone's top)

For each setting: the options that differ from the 2d-hertz small preset
(ensemble.txt lines that differ from the "preset" setting's), the number of
realizations, rho_J as mean +- standard error over the realizations (each
realization's own rho_J: the steepest rise of its Z(rho) between stages,
refined as the ensemble's steepest_rise does), the ensemble's rho_J (from the
stage means, tables/transitions.csv), and Z (particle contacts, rattlers
removed), Z with every particle and phi_c at the first stage at or past the
ensemble's rho_J (transitions.csv).
"""
import csv
import math
import os
import sys


def steepest_rise(rho, z):
    """Midpoint of the steepest secant, moved to the vertex of the parabola through it and its neighbours."""
    mids = [(rho[k] + rho[k + 1]) / 2 for k in range(len(rho) - 1)]
    slopes = [(z[k + 1] - z[k]) / (rho[k + 1] - rho[k]) for k in range(len(rho) - 1)]
    k = max(range(len(slopes)), key=lambda i: slopes[i])
    best = mids[k]
    if 0 < k < len(slopes) - 1:
        x0, x1, x2 = mids[k - 1], mids[k], mids[k + 1]
        y0, y1, y2 = slopes[k - 1], slopes[k], slopes[k + 1]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den
        if a < 0:
            best = min(max(-b / (2 * a), x0), x2)
    return best


def key_values(path):
    out = {}
    with open(path) as f:
        for line in f:
            if " = " in line and not line.startswith("#"):
                k, v = line.rstrip("\n").split(" = ", 1)
                out[k] = v
    return out


def main():
    data = sys.argv[1] if len(sys.argv) > 1 else "docs/data/sensitivity"
    settings = sorted(d for d in os.listdir(data) if os.path.isfile(os.path.join(data, d, "tables", "transitions.csv")))
    base = key_values(os.path.join(data, "preset", "ensemble.txt")) if "preset" in settings else {}
    print("| setting | differs from the preset (ensemble.txt) | realizations | ρ_J ± s.e. (per realization) "
          "| ρ_J (stage means) | Z at first jammed stage | Z (all particles) there | φ_c there |")
    print("|---|---|---|---|---|---|---|---|")
    order = ["preset"] + [s for s in settings if s != "preset"]
    for s in order:
        if s not in settings:
            continue
        d = os.path.join(data, s)
        ens = key_values(os.path.join(d, "ensemble.txt"))
        diff = ", ".join(f"{k} = {v}" for k, v in ens.items() if k in base and base[k] != v
                         and k not in ("gamma_n",)) or "—"
        rhos = []
        for run in sorted(r for r in os.listdir(d) if r.startswith("run-")):
            with open(os.path.join(d, run, "stages.csv")) as f:
                rows = list(csv.DictReader(f))
            rho = [float(r["rho"]) for r in rows]
            z = [float(r["Z"]) for r in rows]
            if len(rho) >= 3:
                rhos.append(steepest_rise(rho, z))
        n = len(rhos)
        mean = sum(rhos) / n
        se = math.sqrt(sum((x - mean) ** 2 for x in rhos) / (n - 1) / n) if n > 1 else float("nan")
        with open(os.path.join(d, "tables", "transitions.csv")) as f:
            t = next(csv.DictReader(f))
        def num(k, digits):
            try:
                return f"{float(t[k]):.{digits}f}"
            except (KeyError, ValueError):
                return "n/a"
        print(f"| {s} | {diff} | {n} | {mean:.4f} ± {se:.4f} | {num('rho_J', 4)} | {num('Z_jammed', 2)} | "
              f"{num('Z_all_at_rho_J', 2)} (at ρ_J) | {num('phi_c_jammed', 3)} |")


if __name__ == "__main__":
    main()
