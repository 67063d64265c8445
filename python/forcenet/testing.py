"""Synthetic networks for tests and benchmarks (not physics): a triangular
lattice whose bonds are kept at random, with exponential forces of mean 1, as
apps/bench/persistence_bench.cpp and gen_contact_network make them; and the
timing of calls on one thread against the same calls on new threads at once,
as the thread test and apps/bench/python_bench.py measure it."""

import threading
import time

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


def serial_and_threaded(fn, inputs):
    """Two timers, each returning wall seconds: `serial()` calls fn(x) for
    every x of `inputs` one after the other on this thread; `threaded()` makes
    a new thread per input (as a user's threading.Thread is new each time),
    starts them all and waits for them."""

    def serial():
        t0 = time.perf_counter()
        for x in inputs:
            fn(x)
        return time.perf_counter() - t0

    def threaded():
        threads = [threading.Thread(target=fn, args=(x,)) for x in inputs]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        return time.perf_counter() - t0

    return serial, threaded
