"""Opens VTK files with VTK's own readers (python3-vtk9) and checks them.

Usage: check_vtk.py FILE [point:NAME] [cell:NAME] [field:NAME] [points=N] [cells=N]
                    [range:cell:NAME=LO,HI] [FILE ...]
A .vtp is read with vtkXMLPolyDataReader; a .pvd is parsed as XML and each
data set it lists is read the same way, their timesteps printed. Every check
that fails is named; the exit code is the number of failures (capped at 1).
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import vtk


def read_vtp(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    if reader.GetErrorCode() != 0 or reader.GetOutput() is None:
        raise SystemExit(f"{path}: VTK could not read it")
    data = reader.GetOutput()
    if data.GetNumberOfPoints() == 0 and Path(path).stat().st_size == 0:
        raise SystemExit(f"{path}: empty file")
    return data


def array(data, where, name):
    holder = {"point": data.GetPointData(), "cell": data.GetCellData(), "field": data.GetFieldData()}[where]
    return holder.GetAbstractArray(name)


def main(argv):
    failures = []
    current = None
    current_path = None
    for arg in argv:
        if arg.endswith(".vtp") or arg.endswith(".pvd"):
            current_path = arg
            if arg.endswith(".pvd"):
                root = ET.parse(arg).getroot()
                entries = root.findall("./Collection/DataSet")
                if not entries:
                    failures.append(f"{arg}: no DataSet")
                times = []
                for e in entries:
                    times.append(float(e.get("timestep")))
                    current = read_vtp(Path(arg).parent / e.get("file"))
                print(f"{arg}: {len(entries)} data sets, times {times}")
            else:
                current = read_vtp(arg)
                print(f"{arg}: {current.GetNumberOfPoints()} points, {current.GetNumberOfCells()} cells")
            continue
        if current is None:
            raise SystemExit(f"check before any file: {arg}")
        if arg.startswith("points="):
            if current.GetNumberOfPoints() != int(arg[7:]):
                failures.append(f"{current_path}: {current.GetNumberOfPoints()} points, want {arg[7:]}")
        elif arg.startswith("cells="):
            if current.GetNumberOfCells() != int(arg[6:]):
                failures.append(f"{current_path}: {current.GetNumberOfCells()} cells, want {arg[6:]}")
        elif arg.startswith("range:"):
            _, where, rest = arg.split(":", 2)
            name, bounds = rest.split("=")
            lo, hi = (float(x) for x in bounds.split(","))
            a = array(current, where, name)
            if a is None:
                failures.append(f"{current_path}: no {where} array {name}")
                continue
            r = a.GetRange()
            if r[0] < lo or r[1] > hi:
                failures.append(f"{current_path}: {name} spans {r}, outside [{lo}, {hi}]")
        else:
            where, name = arg.split(":", 1)
            a = array(current, where, name)
            if a is None:
                failures.append(f"{current_path}: no {where} array {name}")
            else:
                expected = {"point": current.GetNumberOfPoints(), "cell": current.GetNumberOfCells()}.get(where)
                if expected is None:  # field data: one row per entry, at least one
                    if a.GetNumberOfTuples() < 1:
                        failures.append(f"{current_path}: field {name} is empty")
                elif a.GetNumberOfTuples() != expected:
                    failures.append(f"{current_path}: {name} has {a.GetNumberOfTuples()} tuples, want {expected}")
    for f in failures:
        print(f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
