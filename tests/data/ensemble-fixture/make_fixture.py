#!/usr/bin/env python3
"""Writes the small synthetic ensemble fixture used by tests/figures: tables/*.csv
following docs/ensembles.md (a handful of stages and thresholds), and run-01 with
one tiny 2D stage snapshot. The numbers are smooth made-up curves, not physics;
they only have to exercise every column the figures read. Rerun to regenerate:
    python3 make_fixture.py 2d && python3 make_fixture.py 3d --dim 3   (in this directory)
"""
import math, os, random, sys

args = sys.argv[1:]
dim = 3 if "--dim" in args and args[args.index("--dim") + 1] == "3" else 2
if "--dim" in args:
    i = args.index("--dim"); del args[i:i + 2]
out = args[0] if args else os.path.dirname(os.path.abspath(__file__))
rnd = random.Random(7 + dim)
os.makedirs(os.path.join(out, "tables"), exist_ok=True)

def g(x):
    if x is None: return ""
    return "%.10g" % x

def write(name, header, rows):
    with open(os.path.join(out, "tables", name), "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(g(v) if not isinstance(v, str) else v for v in r) + "\n")

rho0, rhoJ = (0.78, 0.83) if dim == 2 else (0.52, 0.57)
stages = list(range(1, 8))
rhos = [rho0 + 0.02 * (k - 1) + 0.0003 * k for k in stages]
realizations = [1, 3, 3, 3, 3, 3, 3]
in_range = [1, 1, 1, 1, 1, 1, 0]
sig = lambda r: 1 / (1 + math.exp(-(r - rhoJ) / 0.01))

sh = ["stage", "target_rho", "rho", "rho_se", "realizations", "Z", "Z_se", "k2", "k2_se", "phi_c", "phi_c_se",
      "mean_force", "mean_force_se", "mean_force_si", "pressure", "pressure_se", "rattler_fraction",
      "B0_N", "B0_N_se", "B1_N", "B1_N_se", "B2_N", "B2_N_se", "B2_skel_N", "B2_skel_N_se",
      "TP0_N", "TP0_N_se", "TP1_N", "TP1_N_se", "TP2_N", "TP2_N_se", "TP2_skel_N",
      "rough_N", "rough_N_se", "weak_N", "weak_N_se", "medium_N", "medium_N_se", "strong_N", "strong_N_se",
      "percolating_share", "Nper_N", "Nper_N_se", "pdf_above_share", "in_range"]
srows = []
for k, rho, R, ok in zip(stages, rhos, realizations, in_range):
    se = (lambda v: None) if R < 2 else (lambda v: abs(v) * 0.05 + 1e-4)
    s = sig(rho)
    Z = 0.5 + 3.5 * s if dim == 2 else 0.5 + 5.5 * s
    B0, B1 = 0.3 * (1 - s) + 0.02, 0.2 * s
    B2 = 0.01 * s if dim == 3 else None
    TP0, TP1, TP2 = 0.8 - 0.4 * s, 0.3 * s, (0.05 * s if dim == 3 else None)
    bins = [0.05 + 0.1 * s, 0.1, 0.04 * s, 0.01 * s]
    perc = min(1.0, s * 1.1)
    nper = 0.2 + 0.7 * s if perc >= 0.5 else None
    row = [k, rho0 + 0.02 * (k - 1), rho, se(0.001), R, Z, se(Z), Z * Z + 1, se(Z * Z), 0.3, se(0.3),
           1e-4 * (1 + 20 * s), se(1e-4), 10 * (1 + 20 * s), 1e-3 * s, se(1e-3), 0.2 * (1 - s),
           B0, se(B0), B1, se(B1), B2, se(B2) if B2 is not None else None,
           (0.02 * s if dim == 3 else None), (se(0.02) if dim == 3 else None),
           TP0, se(TP0), TP1, se(TP1), TP2, se(TP2) if TP2 is not None else None, (0.06 * s if dim == 3 else None)]
    for b in bins: row += [b, se(b)]
    row += [perc, nper, se(nper) if nper is not None else None, 0.001, ok]
    srows.append(row)
write("stages.csv", sh, srows)

th = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
tcols = ["stage", "rho", "F_th", "B0_N", "B0_N_se", "B1_N", "B1_N_se", "B2_N", "B2_N_se", "S_N", "S_N_se",
         "S_plain_N", "S_plain_N_se", "percolating_share", "Nper_N", "Nper_N_se", "Nper_all_N",
         "Sp", "Sp_se", "Sp_nonzero", "in_range"]
trows = []
for k, rho, R, ok in zip(stages, rhos, realizations, in_range):
    se = (lambda v: None) if R < 2 else (lambda v: abs(v) * 0.06 + 1e-4)
    s = sig(rho)
    for f in th:
        B0 = (0.3 * (1 - s) + 0.02) * math.exp(-0.3 * f) + 0.08 * f * math.exp(-f) * s
        B1 = 0.2 * s * math.exp(-f)
        B2 = 0.01 * s * math.exp(-2 * f) if dim == 3 else None
        S = 0.05 + 0.2 * s * math.exp(-((f - 1.2) ** 2))
        perc = max(0.0, min(1.0, 1.2 * s - 0.3 * f))
        nper = (0.9 * s * math.exp(-0.8 * f)) if perc >= 0.5 else None
        sp = 0.0 if f < 0.5 else 1.5 + 0.5 * f + s
        trows.append([k, rho, f, B0, se(B0), B1, se(B1), B2, (se(B2) if B2 is not None else None), S, se(S),
                      S * 0.5, se(S * 0.5), perc, nper, (se(nper) if nper is not None else None),
                      (nper or 0.0) * perc, sp, se(sp) if sp else None, R if sp else 0, ok])
write("thresholds.csv", tcols, trows)

prows = []
for k, rho, R, ok in zip(stages, rhos, realizations, in_range):
    s = sig(rho)
    lam = 1.0 + 0.5 * s
    for b in range(60):
        lo, hi = 0.1 * b, 0.1 * (b + 1)
        mid = 0.5 * (lo + hi)
        d = lam * math.exp(-lam * mid) * (1 + 0.3 * math.sin(3 * mid) * s)
        if b > 45 and k < 3: d = 0.0
        prows.append([k, rho, lo, hi, mid, d, (d * 0.1 if R > 1 else None), ok])
write("pdf.csv", ["stage", "rho", "f_lo", "f_hi", "f_mid", "density", "density_se", "in_range"], prows)

preset = "2d-hertz" if dim == 2 else "3d-hertz"
tr = ["preset", "dim", "law", "particles", "realizations", "stages", "rho_J", "rho_J_width", "rho_J_base",
      "rho_J_amplitude", "rho_J_rms", "rho_J_bracketed", "rho_p_first", "rho_p_stable", "Z_at_rho_J",
      "phi_c_at_rho_J", "rho_max", "mean_force_max_si", "mean_force_cap_si", "rho_shown_max",
      "example_realization", "example_stage", "example_rho", "cpu_seconds", "wall_seconds"]
amp = 1.75 if dim == 2 else 2.75
write("transitions.csv", tr, [[preset, dim, "hertz", 40, 3, len(stages), rhoJ, 0.01, 0.5 + amp, amp, 0.1, 1,
                                rhos[2], rhos[3], 2.25, 0.3, rhos[-1], 210, None, rhos[-2], 1, 4, rhos[3], 12.5, 3.5]])

drows = []
for i in range(60):
    b = rnd.uniform(0.05, 3.5)
    d = max(0.0, b - rnd.expovariate(1.5)) if i % 7 else 0.0
    if i % 5 == 0: d = max(0.0, b - rnd.uniform(0.0, 0.1))
    life = b - d
    binname = "rough" if life <= 0.1 else ("weak" if b < 1 else ("medium" if b < 2.5 else "strong"))
    drows.append([b, d, life, binname])
write("diagram_example.csv", ["birth", "death", "lifespan", "bin"], drows)

# run-01: one tiny stage snapshot (a triangular lattice of bidisperse particles)
run = os.path.join(out, "run-01")
os.makedirs(run, exist_ok=True)
ids, pos = [], {}
n = 0
side = 6 if dim == 2 else 3
for ix in range(side):
    for iy in range(side):
        for iz in range(side if dim == 3 else 1):
            x = ix + 0.5 * (iy % 2) + rnd.uniform(-0.02, 0.02)
            y = iy * 0.866 + rnd.uniform(-0.02, 0.02)
            z = iz * 0.82
            r = 0.5 if (ix + iy + iz) % 3 else 0.45
            pos[n] = (x, y, z, r); n += 1
# stage 6 of the tables (the last one shown) is stage-005 of the run; stage-006
# (stage 7, in_range = 0) is there too and must not be the one drawn.
contacts = []
for i in range(n):
    for j in range(i + 1, n):
        a, b = pos[i], pos[j]
        dist = math.sqrt(sum((a[c] - b[c]) ** 2 for c in range(3)))
        if dist < a[3] + b[3] + 0.08:
            contacts.append((i, j, rnd.expovariate(1.0) * 1e-3))
for stage in (5, 6):
    with open(os.path.join(run, "stage-%03d.positions" % stage), "w") as f:
        f.write("# forcenet positions: ensemble fixture stage %d\n" % stage)
        f.write("# columns: id x y r\n" if dim == 2 else "# columns: id x y z r\n")
        for i in range(n):
            x, y, z, r = pos[i]
            f.write(("%d %.6f %.6f %.6f\n" % (i, x, y, r)) if dim == 2 else ("%d %.6f %.6f %.6f %.6f\n" % (i, x, y, z, r)))
    with open(os.path.join(run, "stage-%03d.contacts" % stage), "w") as f:
        f.write("# forcenet contacts: ensemble fixture stage %d\n# dim %d\n# columns: i j force\n" % (stage, dim))
        for i, j, force in contacts:
            f.write("%d %d %.6g\n" % (i, j, force * (1 + 0.5 * (stage - 5))))
