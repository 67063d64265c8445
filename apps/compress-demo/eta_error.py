#!/usr/bin/python3
"""The error of compress-demo's time left (ETA), measured on whole runs.

Usage: eta_error.py [--keep DIR] COMPRESS_DEMO [PRESET ...]
       eta_error.py --replay DIR [PRESET ...]
       (default: the three presets, --size small; --keep DIR keeps each run
       in DIR/PRESET, its stage lines and wall time in DIR/PRESET/stderr.txt;
       --replay DIR reads those again instead of running)

Runs each preset to its end, reads the ETA printed on every stage line and
compares it with the time that was really left then (the run's wall time
minus the elapsed time of that line). Prints, per preset, the ratio
predicted / actual at the stage lines closest to 10 %, 25 %, 50 % and 75 %
of the run, and the smallest and largest ratio over the lines past 10 %.
"""
import os
import re
import subprocess
import sys
import tempfile
import time

UNIT = {"s": 1.0, "min": 60.0, "h": 3600.0}
LINE = re.compile(r"^\[stage\s+(\d+)\].*elapsed ([\d.]+) (s|min|h)\s+ETA (?:([\d.]+) (s|min|h)|done|\?)")


def run(binary, preset, keep):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(keep, preset) if keep else tmp
        t0 = time.monotonic()
        p = subprocess.run([binary, "--preset", preset, "--size", "small", "--no-topology", "--out-dir", out],
                           stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True, check=True)
        wall = time.monotonic() - t0
        if keep:
            with open(os.path.join(out, "stderr.txt"), "w") as f:
                f.write(p.stderr)
                f.write(f"# wall {wall:.3f} s\n")
    return wall, parse(p.stderr)


def replay(folder, preset):
    with open(os.path.join(folder, preset, "stderr.txt")) as f:
        text = f.read()
    wall = float(re.search(r"^# wall ([\d.]+) s$", text, re.M).group(1))
    return wall, parse(text)


def parse(text):
    points = []
    for line in text.splitlines():
        m = LINE.match(line)
        if not m or m.group(4) is None:
            continue
        elapsed = float(m.group(2)) * UNIT[m.group(3)]
        eta = float(m.group(4)) * UNIT[m.group(5)]
        points.append((elapsed, eta))
    return points


def main():
    args = sys.argv[1:]
    keep = folder = None
    if len(args) >= 2 and args[0] in ("--keep", "--replay"):
        keep, folder = (args[1], None) if args[0] == "--keep" else (None, args[1])
        args = args[2:]
    if not args and not folder:
        sys.exit("usage: " + __doc__.split("Usage: ")[1].split("\n\n")[0])
    binary = None if folder else args[0]
    presets = (args if folder else args[1:]) or ["2d-hertz", "2d-linear", "3d-hertz"]
    print("| preset | wall time | ETA / actual at 10 % | 25 % | 50 % | 75 % | ratio past 10 %: lowest | highest |")
    print("|---|---|---|---|---|---|---|---|")
    for preset in presets:
        wall, points = replay(folder, preset) if folder else run(binary, preset, keep)
        # The printed elapsed time starts after set-up; the rest of the run is wall - elapsed.
        ratios = [(e / wall, eta / (wall - e)) for e, eta in points if wall - e > 0.5]
        def at(f):
            return min(ratios, key=lambda r: abs(r[0] - f))[1] if ratios else float("nan")
        past = [r for f, r in ratios if f >= 0.1] or [float("nan")]
        print(f"| {preset} | {wall:.0f} s | {at(0.1):.2f} | {at(0.25):.2f} | {at(0.5):.2f} | {at(0.75):.2f} | "
              f"{min(past):.2f} | {max(past):.2f} |")


if __name__ == "__main__":
    main()
