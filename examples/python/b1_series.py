"""B1/N against time along a LAMMPS run: every timestep of a dump local file
(or a directory of dumps, or of contact files) through forcenet.snapshots.

    python3 examples/python/b1_series.py RUN.local [--dt DT] [-o b1.png]

RUN.local's companion RUN.local.atoms (a dump custom file), when it exists,
gives positions and radii; --dt turns timesteps into time.
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # headless: write a file, open no window
import matplotlib.pyplot as plt
import numpy as np

import forcenet


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="LAMMPS dump local file, or a directory of snapshots")
    ap.add_argument("--dt", type=float, default=1.0, help="time per timestep (default 1: time in steps)")
    ap.add_argument("--threshold", type=float, default=0.0, help="F_th, in units of the mean force")
    ap.add_argument("-o", "--output", default="b1.png")
    args = ap.parse_args()

    times, b1 = [], []
    for key, net in forcenet.snapshots(args.run):
        r = forcenet.persistence(net)
        times.append(key * args.dt if net.meta["step"] is not None else key)
        b1.append(forcenet.betti(r, [args.threshold])[0, 1] / net.n_particles)
    times, b1 = np.array(times), np.array(b1)

    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(times, b1, "o-")
    ax.set_xlabel("time" if args.dt != 1.0 else "timestep")
    ax.set_ylabel("$B_1/N$ at $F_{{th}} = {:g}$".format(args.threshold))
    ax.set_title(str(args.run).rsplit("/", 1)[-1])
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    for t, b in zip(times, b1):
        print("{:g},{:.6g}".format(t, b))


if __name__ == "__main__":
    main()
