"""Speed of the forcenet Python package (docs/performance.md, section "Python").

    taskset -c 1 env PYTHONPATH=build/ci/python /usr/bin/python3 apps/bench/python_bench.py [--side 275] [--reps 7]
    env PYTHONPATH=build/ci/python /usr/bin/python3 apps/bench/python_bench.py --threads-only [--reps 15]

On a 2D network of about 75 000 particles given as NumPy arrays it times:
  - forcenet.persistence(net) called from Python, against the same library
    calls timed inside C++ (forcenet._core._time_persistence: build_filtration
    + compute_persistence, no Python around them): the ratio is the cost of
    the binding;
  - a python-gudhi pipeline on the same arrays (SimplexTree inserts of the
    vertices at -max incident force and the edges at -force, expansion(2),
    compute_persistence), the way a Python user without forcenet does it;
  - building the ContactNetwork from the arrays, and reading the same network
    from a contact file (what a user had to do before: write, then parse);
and on the paper-size 2000-disk network examples/packing2d-rho085 the call
overhead: Python call minus in-process C++ time. --threads-only times instead
two persistence calls on two 75k networks, serial against two new Python
threads, with the minor page faults per call (docs/python.md, "Threads").

The 75k network is synthetic (forcenet.testing.triangular_lattice: a 275 x 275
triangular lattice whose bonds are kept with probability 2/3, exponential
forces of mean 1; about 150 000 contacts, Z close to 4): the real 75 000-particle
LAMMPS network of the issue is not in the repository. Times are best of --reps.
"""

import argparse
import os
import pathlib
import resource
import sys
import tempfile
import time

import numpy as np

import forcenet

ROOT = pathlib.Path(__file__).resolve().parents[2]


def best(f, reps):
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def interleaved(net, reps):
    py, cpp = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        forcenet.persistence(net)
        py.append(time.perf_counter() - t0)
        cpp.append(forcenet._core._time_persistence(net, "native", 1))
    return min(py), min(cpp)


def threads(side, reps):
    """Two 75k networks: one after the other on this thread, then on two new
    threads at once (new each time, as a user's threading.Thread is), best of
    `reps`; and the minor page faults of the process per call, which count the
    fresh memory the calls touch (the kernel zeroes a page at each)."""
    nets = [forcenet.ContactNetwork(*forcenet.testing.triangular_lattice(side, seed=s)) for s in (1, 2)]
    for n in nets:
        forcenet.persistence(n)  # first calls: the library's scratch arrays are made here

    serial, parallel = forcenet.testing.serial_and_threaded(forcenet.persistence, nets)

    def faults(run, calls):
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        run()
        return (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before) / calls

    f_serial = min(faults(serial, 2) for _ in range(3))
    f_parallel = min(faults(parallel, 2) for _ in range(3))
    # Interleaved, so that a change of the machine's speed during the run
    # (other jobs, a VM's stolen time) reaches both sides alike.
    s, p = float("inf"), float("inf")
    for _ in range(reps):
        s = min(s, serial())
        p = min(p, parallel())
    return s, p, f_serial, f_parallel


def gudhi_pipeline(i, j, f):
    import gudhi

    ids, inverse = np.unique(np.concatenate([i, j]), return_inverse=True)
    u, v = inverse[: len(i)], inverse[len(i):]
    mean = f.mean()
    g = f / mean
    vertex = np.zeros(len(ids))
    np.maximum.at(vertex, u, g)
    np.maximum.at(vertex, v, g)
    st = gudhi.SimplexTree()
    for k, value in enumerate((-vertex).tolist()):
        st.insert([k], value)
    for a, b, x in zip(u.tolist(), v.tolist(), (-g).tolist()):
        st.insert([a, b], x)
    st.expansion(2)
    st.compute_persistence(homology_coeff_field=2, min_persistence=0, persistence_dim_max=True)
    return st


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--side", type=int, default=275, help="lattice side (275: 75 625 particles)")
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--gudhi-reps", type=int, default=3)
    ap.add_argument("--paper", default=str(ROOT / "examples" / "packing2d-rho085.contacts"))
    ap.add_argument("--threads-only", action="store_true",
                    help="only the two-thread speed-up (run it unpinned: it needs two cores)")
    args = ap.parse_args()

    if args.threads_only:
        s, p, f_serial, f_parallel = threads(args.side, args.reps)
        print("two networks of side {}: serial {:.1f} ms, two new threads {:.1f} ms: speed-up {:.2f}x "
              "(best of {}, load {:.1f})".format(args.side, 1e3 * s, 1e3 * p, s / p, args.reps, os.getloadavg()[0]))
        print("minor page faults per call: {:.0f} on this thread, {:.0f} on new threads".format(f_serial, f_parallel))
        return

    i, j, f = forcenet.testing.triangular_lattice(args.side, seed=1)
    # rattlers="keep" everywhere below so that gudhi and forcenet see the same complex.
    opts = dict(rattlers="keep")
    net = forcenet.ContactNetwork(i, j, f)
    print("network: {} particles, {} contacts (synthetic lattice, side {})".format(net.n_particles, net.n_contacts,
                                                                                 args.side))
    print("python {}, numpy {}, affinity {}".format(sys.version.split()[0], np.__version__,
                                                    sorted(os.sched_getaffinity(0))))

    t_build = best(lambda: forcenet.ContactNetwork(i, j, f), args.reps)
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "net.contacts"
        path.write_bytes(forcenet.contacts_text(net))
        t_read = best(lambda: forcenet.read(path), args.reps)

    t_py = best(lambda: forcenet.persistence(net, **opts), args.reps)
    # The Python call and the in-process C++ time of the same library calls
    # (default options: rattlers removed), interleaved so that a change in the
    # machine's load hits both alike.
    t_py_default, t_cpp = interleaved(net, args.reps)
    r = forcenet.persistence(net, **opts)

    t_gudhi = None
    try:
        st = None

        def run_gudhi():
            nonlocal st
            st = gudhi_pipeline(i, j, f)

        t_gudhi = best(run_gudhi, args.gudhi_reps)
        for k in range(2):
            finite = sum(1 for b, d in st.persistence_intervals_in_dimension(k) if np.isfinite(d))
            essential = sum(1 for b, d in st.persistence_intervals_in_dimension(k) if not np.isfinite(d))
            same = finite == len(r.diagrams[k].pairs) and essential == len(r.diagrams[k].essential)
            print("  H{}: forcenet {} + {}, gudhi {} + {} -> {}".format(
                k, len(r.diagrams[k].pairs), len(r.diagrams[k].essential), finite, essential,
                "same counts" if same else "DIFFERENT"))
    except ImportError:
        print("python3-gudhi not installed: no gudhi baseline")

    paper = forcenet.read(args.paper)
    reps_small = max(50, 20 * args.reps)
    t_small_py, t_small_cpp = interleaved(paper, reps_small)

    # The fixed cost of a call: a 3-contact network, where the library's own work is a few microseconds.
    tiny = forcenet.ContactNetwork([0, 1, 2], [1, 2, 0], [1.0, 2.0, 3.0])
    t_tiny_py, t_tiny_cpp = interleaved(tiny, 2000)

    ms = lambda s: 1e3 * s
    print()
    print("75k network (times in ms, best of {}):".format(args.reps))
    print("  ContactNetwork from arrays       {:8.2f}".format(ms(t_build)))
    print("  forcenet.read of the same file   {:8.2f}   ({:.1f}x the arrays)".format(ms(t_read), t_read / t_build))
    print("  persistence, C++ in-process      {:8.2f}".format(ms(t_cpp)))
    print("  persistence from Python          {:8.2f}   ({:.3f}x the C++; goal <= 1.3x)".format(
        ms(t_py_default), t_py_default / t_cpp))
    print("  persistence, rattlers kept       {:8.2f}".format(ms(t_py)))
    if t_gudhi is not None:
        print("  python-gudhi pipeline            {:8.2f}   (forcenet {:.1f}x faster; goal >= 10x)".format(
            ms(t_gudhi), t_gudhi / t_py))
    print("paper size, {} ({} particles), best of {}:".format(pathlib.Path(args.paper).name, paper.n_particles,
                                                              reps_small))
    print("  persistence from Python {:.4f} ms, C++ in-process {:.4f} ms: call overhead {:.4f} ms (goal <= 0.2 ms)"
          .format(ms(t_small_py), ms(t_small_cpp), ms(t_small_py - t_small_cpp)))
    print("a 3-contact network, best of 2000: from Python {:.4f} ms, C++ in-process {:.4f} ms: call overhead {:.4f} ms"
          .format(ms(t_tiny_py), ms(t_tiny_cpp), ms(t_tiny_py - t_tiny_cpp)))


if __name__ == "__main__":
    main()
