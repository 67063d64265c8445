"""The built-in DEM driven from Python: the paper's compression protocol, and
B0/N at F_th = 1 (clusters of contacts stronger than the mean force) against
the packing fraction rho at every relaxed stage.

    python3 examples/python/dem_b0_rho.py [--preset 2d-hertz] [--size small] [--seed 1]
                                          [--rho-max R] [--relax-window W] [-o b0.png]

The defaults are compress-demo's (a few minutes for the small 2D system);
--rho-max 0.8 --relax-window 2000 gives a rough curve in seconds.
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import forcenet


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", default="2d-hertz")
    ap.add_argument("--size", default="small")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rho-max", type=float)
    ap.add_argument("--relax-window", type=int)
    ap.add_argument("-o", "--output", default="b0.png")
    args = ap.parse_args()

    rho, b0 = [], []
    progress = lambda s: print("stage {:2d}: rho {:.4f}  Z {:.3f}".format(s.stage, s.rho, s.Z), flush=True)
    for stage in forcenet.dem.compress(args.preset, args.size, args.seed, rho_max=args.rho_max,
                                       relax_window=args.relax_window, topology=False, progress=progress):
        net = stage.network
        if net.n_contacts == 0:
            continue  # a loose packing before the first contact: no force unit
        r = forcenet.persistence(net, max_hom=0)
        rho.append(stage.rho)
        b0.append(forcenet.betti(r, [1.0])[0, 0] / net.n_particles)

    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(rho, b0, "o-")
    ax.set_xlabel(r"packing fraction $\rho$")
    ax.set_ylabel(r"$B_0/N$ at $F_{th} = 1$")
    ax.set_title("{} {}, seed {}".format(args.preset, args.size, args.seed))
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)


if __name__ == "__main__":
    main()
