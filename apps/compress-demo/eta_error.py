#!/usr/bin/python3
"""The error of compress-demo's time left (ETA), measured on whole runs.

Usage: eta_error.py COMPRESS_DEMO [PRESET ...]   (default: the three presets, --size small)

Runs each preset to its end, reads the ETA printed on every stage line and
compares it with the time that was really left then (the run's wall time
minus the elapsed time of that line). Prints, per preset, the ratio
predicted / actual at the stage lines closest to 10 %, 25 %, 50 % and 75 %
of the run, and the largest |ratio - 1| over the lines past 10 %.
"""
import re
import subprocess
import sys
import tempfile
import time

UNIT = {"s": 1.0, "min": 60.0, "h": 3600.0}
LINE = re.compile(r"^\[stage\s+(\d+)\].*elapsed ([\d.]+) (s|min|h)\s+ETA (?:([\d.]+) (s|min|h)|done|\?)")


def run(binary, preset):
    with tempfile.TemporaryDirectory() as out:
        t0 = time.monotonic()
        p = subprocess.run([binary, "--preset", preset, "--size", "small", "--no-topology", "--out-dir", out],
                           stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True, check=True)
        wall = time.monotonic() - t0
    points = []
    for line in p.stderr.splitlines():
        m = LINE.match(line)
        if not m or m.group(4) is None:
            continue
        elapsed = float(m.group(2)) * UNIT[m.group(3)]
        eta = float(m.group(4)) * UNIT[m.group(5)]
        points.append((elapsed, eta))
    return wall, points


def main():
    binary = sys.argv[1]
    presets = sys.argv[2:] or ["2d-hertz", "2d-linear", "3d-hertz"]
    print("| preset | wall time | ETA / actual at 10 % | 25 % | 50 % | 75 % | max abs error past 10 % |")
    print("|---|---|---|---|---|---|---|")
    for preset in presets:
        wall, points = run(binary, preset)
        # The printed elapsed time starts after set-up; the rest of the run is wall - elapsed.
        ratios = [(e / wall, eta / (wall - e)) for e, eta in points if wall - e > 0.5]
        def at(f):
            return min(ratios, key=lambda r: abs(r[0] - f))[1] if ratios else float("nan")
        past = [abs(r - 1) for f, r in ratios if f >= 0.1]
        print(f"| {preset} | {wall:.0f} s | {at(0.1):.2f} | {at(0.25):.2f} | {at(0.5):.2f} | {at(0.75):.2f} | "
              f"{max(past) * 100 if past else float('nan'):.0f} % |")


if __name__ == "__main__":
    main()
