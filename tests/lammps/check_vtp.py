#!/usr/bin/python3
"""Reads a .vtp written by `pd-tool vtk` with VTK's own XML reader and checks it.

usage: check_vtp.py FILE POINTS LINES ID0 RADIUS0 X0 Y0 Z0 LINE0_ID1 LINE0_ID2 FORCE0
Exits 0 when everything matches, 1 with one line per problem otherwise.
"""
import math
import sys

import vtk


def main():
    path = sys.argv[1]
    points, lines = int(sys.argv[2]), int(sys.argv[3])
    id0, radius0 = int(sys.argv[4]), float(sys.argv[5])
    xyz0 = [float(v) for v in sys.argv[6:9]]
    line0 = (int(sys.argv[9]), int(sys.argv[10]))
    force0 = float(sys.argv[11])
    problems = []

    def expect(cond, what):
        if not cond:
            problems.append(what)

    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    expect(reader.GetErrorCode() == 0, "reader error code %d" % reader.GetErrorCode())
    data = reader.GetOutput()
    expect(data.GetNumberOfPoints() == points, "points: %d, expected %d" % (data.GetNumberOfPoints(), points))
    expect(data.GetNumberOfLines() == lines, "lines: %d, expected %d" % (data.GetNumberOfLines(), lines))
    expect(data.GetNumberOfCells() == lines, "cells: %d, expected %d" % (data.GetNumberOfCells(), lines))
    pd, cd = data.GetPointData(), data.GetCellData()
    expect(pd.GetNumberOfArrays() == 2, "point arrays: %d, expected 2" % pd.GetNumberOfArrays())
    expect(cd.GetNumberOfArrays() == 3, "cell arrays: %d, expected 3" % cd.GetNumberOfArrays())
    arrays = {}
    for name, where, n in [("id", pd, points), ("radius", pd, points),
                           ("force", cd, lines), ("force_normalized", cd, lines), ("cluster_birth", cd, lines)]:
        a = where.GetArray(name)
        if a is None:
            problems.append("no array " + name)
            continue
        expect(a.GetNumberOfTuples() == n, "%s: %d tuples, expected %d" % (name, a.GetNumberOfTuples(), n))
        arrays[name] = [a.GetValue(k) for k in range(a.GetNumberOfTuples())]
    if problems:
        print("\n".join(problems))
        return 1
    ids = arrays["id"]
    expect(ids[0] == id0, "id[0] = %s, expected %d" % (ids[0], id0))
    expect(arrays["radius"][0] == radius0, "radius[0] = %r, expected %r" % (arrays["radius"][0], radius0))
    p0 = data.GetPoint(0)
    expect(list(p0) == xyz0, "point 0 = %r, expected %r" % (p0, xyz0))
    cell = data.GetCell(0)
    expect(cell.GetCellType() == vtk.VTK_LINE, "cell 0 is not a line")
    ends = (ids[cell.GetPointId(0)], ids[cell.GetPointId(1)])
    expect(ends == line0, "line 0 joins ids %r, expected %r" % (ends, line0))
    expect(arrays["force"][0] == force0, "force[0] = %r, expected %r" % (arrays["force"][0], force0))
    # Births: -1 outside the filtration, else at least the contact's own force;
    # the strongest contact's cluster is born at that force.
    f, b = arrays["force_normalized"], arrays["cluster_birth"]
    for k in range(lines):
        expect(b[k] == -1 or b[k] >= f[k], "cluster_birth[%d] = %r < force %r" % (k, b[k], f[k]))
    expect(max(b) == max(f), "max cluster_birth %r != max force %r" % (max(b), max(f)))
    if problems:
        print("\n".join(problems))
        return 1
    print("ok: %d points, %d lines" % (points, lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
