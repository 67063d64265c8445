#!/usr/bin/python3
"""Stiffest and most damped collective modes of a 2D compress-demo snapshot.

Builds, from one stage's positions and contacts, the linearised stiffness
matrix K and damping matrix C of the packing (every particle has x, y and its
rotation; a contact couples its particles' relative normal velocity and the
relative tangential velocity of the contact point, rotation included, walls
being infinitely heavy) and prints the largest eigenvalues of M^-1 C (the
fastest damping rate, lambda) and M^-1 K (omega^2), times the run's dt.
The damping coefficients are those of dem/src/contact_law.hpp: gamma x^(1/2),
capped per contact at damping_limit / (dt * inverse effective mass), the
tangential inverse mass counting rotation (1/m + r^2/I per body). Stiffness:
1.5 k_n x^(1/2) along the normal, k_t x^(1/2) across it. A contact at its
Coulomb cap (tangential >= 0.999 mu normal in the .contacts file) is taken as
sliding: no tangential stiffness or damping (the cap scales both away).

The per-contact cap keeps each contact's lambda dt <= damping_limit; this shows
what a particle's several contacts add up to. Gear's predictor-corrector is
unstable for lambda dt above about 0.28 and omega dt above about 0.3; velocity
Verlet for lambda dt above 2 and omega dt above 2 (docs/dem.md, "Stability").
The amplification per step of both linearised schemes is measured too, by
power iteration over 3000 steps of the full system; about 1.0005 means no
exponential growth (particles without contacts drift linearly, which reads as
ln 2 / 1500 per step over the second half of the iterations).

Hertz law, 2D, grid start (for the walls, see snapshot_overlaps.py).
Usage: /usr/bin/python3 scripts/diagnose/damping_modes.py RUN_DIR STAGE [STAGE...]
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from snapshot_overlaps import box_walls, read_run_txt, stage_rhos  # noqa: E402


def modes(run, stage):
    p = read_run_txt(run)
    k_n, g_n, k_t, g_t = (float(p[k]) for k in ("k_n", "gamma_n", "k_t", "gamma_t"))
    mu, dt, kappa = float(p["mu"]), float(p["dt"]), float(p["damping_limit"])
    rho = stage_rhos(run)[stage]
    data = np.loadtxt(os.path.join(run, "stage-%03d.positions" % stage), comments="#")
    x, y, r = data[:, 1], data[:, 2], data[:, 3]
    n = len(r)
    d2 = (2 * r) ** 2
    m = d2 / d2.mean()  # dem/src/packing.cpp: mass d^dim / mean d^dim
    inertia = 0.5 * m * r * r
    lever = r * r / inertia
    lo, hi = box_walls(p, r, rho)
    # Which contacts slide (at the Coulomb cap), from the .contacts file.
    sliding = set()
    with open(os.path.join(run, "stage-%03d.contacts" % stage)) as f:
        for line in f:
            if line.startswith("#"):
                continue
            a, b, _, fn, ft = line.split()
            if mu > 0 and float(fn) > 0 and float(ft) >= 0.999 * mu * float(fn):
                sliding.add((int(a), b))
    dof = 3 * n
    K = np.zeros((dof, dof))
    C = np.zeros((dof, dof))
    worst_contact = 0.0

    def add(rows, vec, stiff, damp):
        # One constraint row B (velocity -> relative velocity): K += k B^T B, C += c B^T B.
        for ia, va in zip(rows, vec):
            for ib, vb in zip(rows, vec):
                K[ia, ib] += stiff * va * vb
                C[ia, ib] += damp * va * vb

    def damping(gamma, root, inv_mass):
        c = gamma * root
        if kappa > 0 and c * inv_mass > kappa / dt:
            c = kappa / (dt * inv_mass)
        return c

    # Pairs.
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    dist = np.sqrt(dx * dx + dy * dy)
    ov = r[:, None] + r[None, :] - dist
    ii, jj = np.nonzero(np.triu(ov > 0, 1))
    for i, j in zip(ii, jj):
        o = ov[i, j]
        nx, ny = dx[i, j] / dist[i, j], dy[i, j] / dist[i, j]
        tx, ty = -ny, nx
        root = math.sqrt(o)
        inv_n = 1 / m[i] + 1 / m[j]
        inv_t = inv_n + lever[i] + lever[j]
        cn = damping(g_n, root, inv_n)
        worst_contact = max(worst_contact, cn * inv_n * dt)
        add([3 * i, 3 * i + 1, 3 * j, 3 * j + 1], [nx, ny, -nx, -ny], 1.5 * k_n * root, cn)
        if mu > 0 and (i, str(j)) not in sliding and (j, str(i)) not in sliding:
            ct = damping(g_t, root, inv_t)
            worst_contact = max(worst_contact, ct * inv_t * dt)
            add([3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2], [tx, ty, -r[i], -tx, -ty, -r[j]],
                k_t * root, ct)
    # Walls: (name, axis, normal sign into the box, distance).
    n_walls = 0
    for name, axis, sign, gap in (("x-", 0, 1, x - lo), ("x+", 0, -1, hi - x), ("y-", 1, 1, y - lo),
                                  ("y+", 1, -1, hi - y)):
        for i in np.nonzero(r - gap > 0)[0]:
            n_walls += 1
            o = r[i] - gap[i]
            root = math.sqrt(o)
            nvec = [0.0, 0.0]
            nvec[axis] = sign
            tx, ty = -nvec[1], nvec[0]
            cn = damping(g_n, root, 1 / m[i])
            worst_contact = max(worst_contact, cn / m[i] * dt)
            add([3 * i, 3 * i + 1], nvec, 1.5 * k_n * root, cn)
            if mu > 0 and (int(i), name) not in sliding:
                ct = damping(g_t, root, 1 / m[i] + lever[i])
                worst_contact = max(worst_contact, ct * (1 / m[i] + lever[i]) * dt)
                add([3 * i, 3 * i + 1, 3 * i + 2], [tx, ty, -r[i]], k_t * root, ct)
    minv_half = 1 / np.sqrt(np.stack([m, m, inertia], 1).reshape(-1))  # x, y, rotation of each particle
    AC = C * minv_half[:, None] * minv_half[None, :]  # M^-1/2 C M^-1/2: the eigenvalues of M^-1 C
    AK = K * minv_half[:, None] * minv_half[None, :]
    lam = np.linalg.eigvalsh(AC)
    om2 = np.linalg.eigvalsh(AK)
    growth = {kind: step_growth(kind, AK, AC, dt) for kind in ("gear", "verlet")}
    print("%s stage %d rho %.4f dt %g: %d pair and %d wall contacts (%d sliding); largest per-contact lambda dt %.3f; "
          "modes: lambda dt max %.3f (%d modes above 0.28), omega dt max %.3f (%d above 0.3)"
          % (run, stage, rho, dt, len(ii), n_walls, len(sliding), worst_contact, lam.max() * dt,
             int(np.sum(lam * dt > 0.28)), math.sqrt(max(om2.max(), 0)) * dt, int(np.sum(np.sqrt(np.clip(om2, 0, None)) * dt > 0.3))))
    print("    amplification per step of the linearised scheme at this dt (power iteration, %d steps): "
          "Gear %.6f, velocity Verlet %.6f" % (ITERATIONS, growth["gear"], growth["verlet"]))


ITERATIONS = 3000
GEAR_C = np.array([19 / 90, 3 / 4, 1, 1 / 2, 1 / 12])  # dem/include/forcenet/dem/simulation.hpp kGearCorrector


def step_growth(kind, AK, AC, dt):
    """The largest amplification per step of the scheme on q'' = -AK q - AC q' (power iteration)."""
    rng = np.random.default_rng(1)
    dof = AK.shape[0]
    if kind == "gear":
        r = rng.standard_normal((5, dof))  # scaled derivatives r_k = dt^k / k! q^(k)
    else:
        r = rng.standard_normal((3, dof))  # q, v, a
    r /= np.linalg.norm(r)
    log_growth = 0.0
    for it in range(ITERATIONS):
        if kind == "gear":
            r[0] += r[1] + r[2] + r[3] + r[4]
            r[1] += 2 * r[2] + 3 * r[3] + 4 * r[4]
            r[2] += 3 * r[3] + 6 * r[4]
            r[3] += 4 * r[4]
            a = -(AK @ r[0]) - (AC @ (r[1] / dt))
            corr = 0.5 * dt * dt * a - r[2]
            for k in range(5):
                r[k] += GEAR_C[k] * corr
        else:
            r[0] += r[1] * dt + r[2] * (0.5 * dt * dt)
            r[1] += r[2] * (0.5 * dt)
            r[2] = -(AK @ r[0]) - (AC @ r[1])
            r[1] += r[2] * (0.5 * dt)
        norm = np.linalg.norm(r)
        r /= norm
        if it >= ITERATIONS // 2:
            log_growth += math.log(norm)
    return math.exp(log_growth / (ITERATIONS - ITERATIONS // 2))


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    run = argv[0]
    for f in ("run.txt", "stages.csv"):
        if not os.path.exists(os.path.join(run, f)):
            sys.stderr.write("damping_modes.py: %s: no %s\n" % (run, f))
            return 2
    p = read_run_txt(run)
    if p.get("law") != "hertz":
        sys.stderr.write("damping_modes.py: %s: law %s; only hertz is handled\n" % (run, p.get("law")))
        return 2
    rhos = stage_rhos(run)
    stages = []
    for s in argv[1:]:
        if not s.isdigit() or int(s) not in rhos or not os.path.exists(
                os.path.join(run, "stage-%03d.positions" % int(s))):
            sys.stderr.write("damping_modes.py: %s: no stage %s with a snapshot\n" % (run, s))
            return 2
        stages.append(int(s))
    for s in stages:
        modes(run, s)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
