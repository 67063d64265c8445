"""Synthetic networks for tests and benchmarks (not physics): a triangular
lattice whose bonds are kept at random, with exponential forces of mean 1, as
apps/bench/persistence_bench.cpp and gen_contact_network make them."""

import numpy as np


def triangular_lattice(side, keep=2.0 / 3.0, seed=1):
    """Arrays (i, j, force) of a side x side triangular lattice (a square grid
    with one diagonal per cell, open boundaries) whose bonds are kept with
    probability `keep` (2/3 gives Z close to 4, as in a jammed 2D packing).
    Particle ids are 0..side^2-1; with keep < 1 some particles may have no
    contact at all."""
    rng = np.random.default_rng(seed)
    idx = np.arange(side * side, dtype=np.int64).reshape(side, side)
    right = (idx[:, :-1].ravel(), idx[:, 1:].ravel())
    up = (idx[:-1, :].ravel(), idx[1:, :].ravel())
    diag = (idx[:-1, :-1].ravel(), idx[1:, 1:].ravel())
    i = np.concatenate([right[0], up[0], diag[0]])
    j = np.concatenate([right[1], up[1], diag[1]])
    kept = rng.random(i.size) < keep
    i, j = i[kept], j[kept]
    force = rng.exponential(1.0, i.size)
    return i, j, force
