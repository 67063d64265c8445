"""The H0 persistence diagram of a network with the paper's four bins shaded
(Kovalcinova, Taranto & Kondic, Sec. V B; docs/conventions.md): rough
(b - d <= 0.1), weak (b < 1), medium (1 <= b < 2.5), strong (b >= 2.5), in
units of the mean force. Essential classes are drawn at d = 0.

    python3 examples/python/diagram_bins.py [NETWORK.contacts] [-o diagram.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import forcenet

HERE = pathlib.Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("network", nargs="?", default=str(HERE.parent / "packing2d-rho085.contacts"))
    ap.add_argument("-o", "--output", default="diagram.png")
    args = ap.parse_args()

    r = forcenet.persistence(forcenet.read(args.network))
    d0 = r.diagrams[0]
    pts = np.concatenate([d0.pairs, np.column_stack([d0.essential, np.zeros_like(d0.essential)])])
    top = max(3.0, 1.05 * pts[:, 0].max())

    fig, ax = plt.subplots(figsize=(5, 5))
    # The bins as regions of the (death, birth) half-plane above the diagonal.
    b = np.linspace(0, top, 400)
    ax.fill_between(b, b - 0.1, b, color="0.85", label="rough: b - d ≤ 0.1")
    for lo, hi, colour, name in [(0, 1, "tab:blue", "weak: b < 1"), (1, 2.5, "tab:orange", "medium: 1 ≤ b < 2.5"),
                                 (2.5, top, "tab:red", "strong: b ≥ 2.5")]:
        ax.fill_between([0, top], [lo, lo], [hi, hi], color=colour, alpha=0.15, label=name)
    ax.fill_between(b, 0, b, color="white")  # below the diagonal: no points
    ax.fill_between(b, b - 0.1, b, color="0.85")
    ax.plot([0, top], [0, top], "k-", lw=0.8)
    ax.scatter(d0.pairs[:, 1], d0.pairs[:, 0], s=10, c="k", label="finite pairs")
    ax.scatter(np.zeros_like(d0.essential), d0.essential, s=30, marker="^", c="k", label="essential (d = 0)")
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    ax.set_xlabel("death d (force / mean)")
    ax.set_ylabel("birth b (force / mean)")
    counts = forcenet.bins(r)
    ax.set_title("H0: " + ", ".join("{} {}".format(k, v) for k, v in counts.items()))
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(counts)


if __name__ == "__main__":
    main()
