#!/usr/bin/python3
"""Convert one LAMMPS granular snapshot to forcenet's plain contact format.

Inputs (as written by in.packing2d / in.packing3d, one snapshot per file):
  --local   dump local with columns  [index] i j force p1 p2 p3 p4 [dist]
            from  compute property/local patom1 patom2  and
                  compute pair/local force p1 p2 p3 p4 dist   (pair_style granular:
            force = normal force (repulsive > 0, includes normal damping),
            p1..p3 = tangential force vector on atom i, p4 = its magnitude)
  --atoms   dump custom with columns  id type x y z radius  and optionally, per wall,
            the per-atom arrays of fix wall/gran/region ... contacts, named
            f_w<wall><anything>[k] with <wall> one of xlo xhi ylo yhi zlo zhi and
            k = 1 (contact flag), 2..4 (force on the atom); other columns are ignored
  --walls   "key value" lines (dim, step, natoms, x- x+ y- y+ [z- z+], ...):
            the wall positions at dump time, used for the packing fraction
Outputs:
  --contacts  NAME.contacts:  i j force normal tangential   (force = sqrt(n^2 + t^2))
              wall contacts:  id wall force normal tangential, wall in x- x+ y- y+ z- z+
  --positions NAME.positions: id x y r (2D) or id x y z r (3D), every atom

Each unordered pair is written once: if LAMMPS lists a pair twice (newton off across
processors) the two rows must agree and one is kept. Rows of pairs that do not touch
(dist > r_i + r_j) must carry zero force and are dropped. Prints a one-line summary
(N, contacts, wall contacts, rattlers, Z, rho) on stdout. Exit status 2 with a
"file:line: message" on stderr for malformed input.
"""

import argparse
import math
import os
import sys
import tempfile

WALL_NAMES = {"xlo": "x-", "xhi": "x+", "ylo": "y-", "yhi": "y+", "zlo": "z-", "zhi": "z+"}
WALL_AXIS = {"x-": (0, +1), "x+": (0, -1), "y-": (1, +1), "y+": (1, -1), "z-": (2, +1), "z+": (2, -1)}
REL_TOL = 1e-9


class InputError(Exception):
    def __init__(self, path, line, message):
        super().__init__(f"{path}:{line}: {message}")


def fmt(x):
    return "%.17g" % x


def parse_int(tok, path, line, what):
    try:
        return int(tok)
    except ValueError:
        raise InputError(path, line, f"{what} {tok!r} is not an integer") from None


def parse_float(tok, path, line, what):
    try:
        v = float(tok)
    except ValueError:
        raise InputError(path, line, f"{what} {tok!r} is not a number") from None
    if not math.isfinite(v):
        raise InputError(path, line, f"{what} is {tok} (not finite)")
    return v


def read_dump(path, kind):
    """Read a single-snapshot LAMMPS dump (kind 'ENTRIES' for local, 'ATOMS' for custom).

    Returns (timestep, column names, list of (line number, fields)).
    """
    try:
        with open(path, encoding="ascii", errors="replace") as f:
            lines = f.read().split("\n")
    except OSError as e:
        raise InputError(path, 0, f"cannot read: {e.strerror}") from None
    if lines and lines[-1] == "":
        lines.pop()
    n = 0

    def expect(prefix):
        nonlocal n
        if n >= len(lines):
            raise InputError(path, n, f"unexpected end of file, expected '{prefix}'")
        if not lines[n].startswith(prefix):
            raise InputError(path, n + 1, f"expected '{prefix}', got {lines[n][:60]!r}")
        n += 1
        return lines[n - 1][len(prefix):]

    expect("ITEM: TIMESTEP")
    if n >= len(lines):
        raise InputError(path, n, "unexpected end of file after ITEM: TIMESTEP")
    step = parse_int(lines[n].strip(), path, n + 1, "timestep")
    n += 1
    count_item = "ITEM: NUMBER OF ENTRIES" if kind == "ENTRIES" else "ITEM: NUMBER OF ATOMS"
    expect(count_item)
    if n >= len(lines):
        raise InputError(path, n, f"unexpected end of file after {count_item}")
    count = parse_int(lines[n].strip(), path, n + 1, "row count")
    n += 1
    expect("ITEM: BOX BOUNDS")
    n += 3
    header = expect(f"ITEM: {kind}")
    columns = header.split()
    if not columns:
        raise InputError(path, n, f"ITEM: {kind} line names no columns")
    rows = []
    for _ in range(count):
        if n >= len(lines):
            raise InputError(path, n, f"file ends after {len(rows)} of {count} rows")
        fields = lines[n].split()
        if len(fields) != len(columns):
            raise InputError(path, n + 1, f"expected {len(columns)} fields, got {len(fields)}")
        rows.append((n + 1, fields))
        n += 1
    while n < len(lines) and not lines[n].strip():
        n += 1
    if n < len(lines):
        if lines[n].startswith("ITEM: TIMESTEP"):
            raise InputError(path, n + 1, "more than one snapshot in the file (expected exactly one)")
        raise InputError(path, n + 1, f"unexpected text after the last row: {lines[n][:60]!r}")
    return step, columns, rows


def read_walls(path):
    info = {}
    try:
        with open(path, encoding="ascii", errors="replace") as f:
            for k, line in enumerate(f, 1):
                fields = line.split()
                if not fields or fields[0].startswith("#"):
                    continue
                if len(fields) != 2:
                    raise InputError(path, k, f"expected 'key value', got {line.strip()[:60]!r}")
                key, val = fields
                if key in info:
                    raise InputError(path, k, f"key {key!r} appears twice")
                info[key] = (k, val)
    except OSError as e:
        raise InputError(path, 0, f"cannot read: {e.strerror}") from None
    return info


def wall_value(info, path, key, kind=float):
    if key not in info:
        raise InputError(path, 0, f"missing key {key!r}")
    line, val = info[key]
    if kind is int:
        return parse_int(val, path, line, key)
    return parse_float(val, path, line, key)


def read_atoms(path, dim):
    step, columns, rows = read_dump(path, "ATOMS")
    need = ["id", "x", "y", "z", "radius"]
    for c in need:
        if c not in columns:
            raise InputError(path, 9, f"column {c!r} missing from ITEM: ATOMS")
    col = {c: columns.index(c) for c in need}
    # wall fix columns: f_w<wall><suffix>[k]
    wall_cols = {}  # (wall name, fix id) -> {k: column index}
    for idx, c in enumerate(columns):
        if not (c.startswith("f_w") and c.endswith("]") and "[" in c):
            continue
        fix_id = c[2:c.index("[")]
        k = parse_int(c[c.index("[") + 1:-1], path, 9, f"array index in column {c!r}")
        w = fix_id[1:4]
        if w not in WALL_NAMES:
            continue
        wall_cols.setdefault((WALL_NAMES[w], fix_id), {})[k] = idx
    for (w, fix_id), ks in wall_cols.items():
        for k in (1, 2, 3, 4):
            if k not in ks:
                raise InputError(path, 9, f"wall fix {fix_id}: column f_{fix_id}[{k}] missing")
    atoms = {}
    walls = {}  # (id, wall) -> (line, fx, fy, fz)
    for line, f in rows:
        i = parse_int(f[col["id"]], path, line, "atom id")
        if i in atoms:
            raise InputError(path, line, f"atom id {i} appears twice (first on line {atoms[i][0]})")
        x = parse_float(f[col["x"]], path, line, "x")
        y = parse_float(f[col["y"]], path, line, "y")
        z = parse_float(f[col["z"]], path, line, "z")
        r = parse_float(f[col["radius"]], path, line, "radius")
        if r <= 0:
            raise InputError(path, line, f"radius {r!r} is not positive")
        if dim == 2 and z != 0.0:
            raise InputError(path, line, f"atom {i}: z = {z!r} in a 2D snapshot")
        atoms[i] = (line, x, y, z, r)
        for (w, fix_id), ks in wall_cols.items():
            flag = parse_float(f[ks[1]], path, line, f"f_{fix_id}[1]")
            fv = [parse_float(f[ks[k]], path, line, f"f_{fix_id}[{k}]") for k in (2, 3, 4)]
            if flag == 0.0:
                if any(v != 0.0 for v in fv):
                    raise InputError(path, line, f"atom {i}: wall {w} force without contact flag")
                continue
            if flag != 1.0:
                raise InputError(path, line, f"atom {i}: wall {w} contact flag {flag!r} is not 0 or 1")
            if (i, w) in walls:
                raise InputError(path, line, f"atom {i} touches wall {w} in two fixes")
            walls[(i, w)] = (line, fv)
    return step, atoms, walls


def read_contacts(path, atoms, atoms_path):
    step, columns, rows = read_dump(path, "ENTRIES")
    offset = 1 if columns[0] == "index" else 0
    if len(columns) - offset not in (7, 8):
        raise InputError(path, 9, "expected columns [index] i j force p1 p2 p3 p4 [dist], "
                                  f"got {len(columns)}: {' '.join(columns)}")
    has_dist = len(columns) - offset == 8
    pairs = {}  # (min, max) -> (line, fn, ft)
    dropped = 0
    for line, f in rows:
        f = f[offset:]
        i = parse_int(f[0], path, line, "atom id i")
        j = parse_int(f[1], path, line, "atom id j")
        fn = parse_float(f[2], path, line, "normal force")
        t = [parse_float(f[k], path, line, "tangential force component") for k in (3, 4, 5)]
        ft = parse_float(f[6], path, line, "tangential force magnitude")
        if i == j:
            raise InputError(path, line, f"self-contact of atom {i}")
        for a in (i, j):
            if a not in atoms:
                raise InputError(path, line, f"atom id {a} is not in {atoms_path}")
        if ft < 0:
            raise InputError(path, line, f"tangential magnitude {ft!r} is negative")
        tmag = math.sqrt(t[0] ** 2 + t[1] ** 2 + t[2] ** 2)
        if abs(tmag - ft) > REL_TOL * max(ft, 1e-300) and abs(tmag - ft) > 1e-15 * max(1.0, fn):
            raise InputError(path, line, f"p4 = {ft!r} but |(p1,p2,p3)| = {tmag!r}")
        xi, yi, zi, ri = atoms[i][1:]
        xj, yj, zj, rj = atoms[j][1:]
        if has_dist:
            dist = parse_float(f[7], path, line, "dist")
            dpos = math.sqrt((xi - xj) ** 2 + (yi - yj) ** 2 + (zi - zj) ** 2)
            if abs(dist - dpos) > 1e-9 * max(1.0, dpos):
                raise InputError(path, line, f"dist {dist!r} disagrees with the positions ({dpos!r})")
        else:
            dist = math.sqrt((xi - xj) ** 2 + (yi - yj) ** 2 + (zi - zj) ** 2)
        if dist > ri + rj:
            if fn != 0.0 or ft != 0.0:
                raise InputError(path, line, f"pair {i} {j} does not touch but has force {fn!r}")
            dropped += 1
            continue
        if fn < 0:
            raise InputError(path, line, f"normal force {fn!r} is negative (attractive)")
        key = (min(i, j), max(i, j))
        if key in pairs:
            l0, fn0, ft0 = pairs[key]
            if abs(fn - fn0) > REL_TOL * max(abs(fn0), 1e-300) or \
               abs(ft - ft0) > REL_TOL * max(abs(ft0), 1e-300) + 1e-15 * max(1.0, fn0):
                raise InputError(path, line, f"pair {key[0]} {key[1]} listed twice with different "
                                             f"forces (first on line {l0})")
            continue
        pairs[key] = (line, fn, ft)
    return step, pairs, dropped


def write_atomic(path, text):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-" + os.path.basename(path) + ".", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="ascii") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--local", required=True, help="dump local file (contacts)")
    ap.add_argument("--atoms", required=True, help="dump custom file (positions, wall contacts)")
    ap.add_argument("--walls", required=True, help="wall positions file printed by the input script")
    ap.add_argument("--contacts", required=True, help="output NAME.contacts")
    ap.add_argument("--positions", required=True, help="output NAME.positions")
    ap.add_argument("--system", default="LAMMPS granular packing", help="system description for the header")
    ap.add_argument("--script", default="?", help="input script name for the header")
    ap.add_argument("--lammps", default="?", help="LAMMPS version for the header")
    ap.add_argument("--no-walls", action="store_true", help="do not emit wall contacts")
    args = ap.parse_args(argv)

    try:
        winfo = read_walls(args.walls)
        dim = wall_value(winfo, args.walls, "dim", int)
        if dim not in (2, 3):
            raise InputError(args.walls, winfo["dim"][0], f"dim must be 2 or 3, got {dim}")
        wstep = wall_value(winfo, args.walls, "step", int)
        natoms = wall_value(winfo, args.walls, "natoms", int)
        extent = []
        for ax in "xyz"[:dim]:
            lo = wall_value(winfo, args.walls, ax + "-")
            hi = wall_value(winfo, args.walls, ax + "+")
            if hi <= lo:
                raise InputError(args.walls, winfo[ax + "+"][0], f"wall {ax}+ is not above {ax}-")
            extent.append(hi - lo)

        astep, atoms, walls = read_atoms(args.atoms, dim)
        cstep, pairs, dropped = read_contacts(args.local, atoms, args.atoms)
        if not (astep == cstep == wstep):
            raise InputError(args.atoms, 2, f"timesteps differ: atoms {astep}, local {cstep}, walls {wstep}")
        if len(atoms) != natoms:
            raise InputError(args.atoms, 4, f"{len(atoms)} atoms but the walls file says {natoms}")
    except InputError as e:
        print(f"dump_to_contacts: {e}", file=sys.stderr)
        return 2

    # packing fraction from radii and wall positions
    if dim == 2:
        vol_p = sum(math.pi * a[4] ** 2 for a in atoms.values())
        vol = extent[0] * extent[1]
    else:
        vol_p = sum(4.0 / 3.0 * math.pi * a[4] ** 3 for a in atoms.values())
        vol = extent[0] * extent[1] * extent[2]
    rho = vol_p / vol

    wall_rows = []
    if not args.no_walls:
        for (i, w), (line, fv) in sorted(walls.items()):
            axis, sign = WALL_AXIS[w]
            if axis >= dim:
                print(f"dump_to_contacts: {args.atoms}:{line}: wall {w} in a {dim}D snapshot", file=sys.stderr)
                return 2
            fn = sign * fv[axis]
            if fn < -1e-12 * max(1.0, abs(fv[axis])):
                print(f"dump_to_contacts: {args.atoms}:{line}: atom {i}: wall {w} pulls the atom "
                      f"(normal component {fv[axis]!r})", file=sys.stderr)
                return 2
            fn = max(fn, 0.0)
            ft = math.sqrt(sum(fv[k] ** 2 for k in range(3) if k != axis))
            wall_rows.append((i, w, fn, ft))

    prov = (f"{args.system}, N={len(atoms)}, rho={rho:.4f} (radii and wall positions at step {wstep}), "
            f"LAMMPS {args.lammps}, script {args.script}")
    out = [f"# forcenet contacts: {prov}", f"# dim {dim}", "# columns: i j force normal tangential"]
    for (i, j), (_, fn, ft) in sorted(pairs.items()):
        out.append(f"{i} {j} {fmt(math.hypot(fn, ft))} {fmt(fn)} {fmt(ft)}")
    for i, w, fn, ft in wall_rows:
        out.append(f"{i} {w} {fmt(math.hypot(fn, ft))} {fmt(fn)} {fmt(ft)}")
    contacts_text = "\n".join(out) + "\n"

    cols = "id x y r" if dim == 2 else "id x y z r"
    out = [f"# forcenet positions: {prov}", f"# columns: {cols}"]
    for i in sorted(atoms):
        _, x, y, z, r = atoms[i]
        if dim == 2:
            out.append(f"{i} {fmt(x)} {fmt(y)} {fmt(r)}")
        else:
            out.append(f"{i} {fmt(x)} {fmt(y)} {fmt(z)} {fmt(r)}")
    positions_text = "\n".join(out) + "\n"

    write_atomic(args.contacts, contacts_text)
    write_atomic(args.positions, positions_text)

    # summary: rattlers = fewer than 2 particle-particle contacts (one pass, as in the paper)
    deg = dict.fromkeys(atoms, 0)
    for i, j in pairs:
        deg[i] += 1
        deg[j] += 1
    rattlers = {i for i, d in deg.items() if d < 2}
    c_nr = sum(1 for i, j in pairs if i not in rattlers and j not in rattlers)
    n_nr = len(atoms) - len(rattlers)
    z = 2.0 * c_nr / n_nr if n_nr else float("nan")
    forces = [math.hypot(fn, ft) for (_, fn, ft) in pairs.values()]
    mean_f = sum(forces) / len(forces) if forces else float("nan")
    zero = sum(1 for f in forces if f == 0.0)
    print(f"{os.path.basename(args.contacts)}: dim {dim} N {len(atoms)} rho {rho:.4f} "
          f"contacts {len(pairs)} wall_contacts {len(wall_rows)} zero_force {zero} "
          f"rattlers {len(rattlers)} Z {z:.3f} (Z_all {2.0 * len(pairs) / len(atoms):.3f}) "
          f"mean_force {mean_f:.6g} dropped_nontouching {dropped}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
