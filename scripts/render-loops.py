#!/usr/bin/python3
"""Renders a packing coloured by its most persistent loops, with VTK offscreen.

    /usr/bin/python3 scripts/render-loops.py NETWORK.vtp OUT.png [--size 800]

NETWORK.vtp is what `pd-tool vtk FILE --features 1:5 -o NETWORK.vtp` writes
(docs/visualization.md): particles carry their radius and feature_h1 (the rank
of the loop they lie on, -1 for none), contacts carry feature_h1 too. Particles
are drawn as disks (2D) or spheres (3D) of their radius, light grey unless on
one of the loops; the contacts of each loop are drawn as thick lines in the
loop's colour, the other contacts as thin grey lines. Needs Debian's
python3-vtk9 (use /usr/bin/python3, not a pyenv python3). Debian's VTK
renders through X: without a DISPLAY the script runs itself again under
xvfb-run (Debian package xvfb), a virtual screen nobody sees. The picture is
written to a temporary name and renamed, so a failure leaves none.
"""
import argparse
import os
import shutil
import subprocess
import sys

import vtk

# Five well-separated colours (rank 0 = most persistent first).
COLOURS = [(0.84, 0.15, 0.16), (0.12, 0.47, 0.71), (0.17, 0.63, 0.17), (1.0, 0.50, 0.05), (0.58, 0.40, 0.74)]
GREY = (0.82, 0.82, 0.82)


def fail(message):
    print(f"render-loops: {message}", file=sys.stderr)
    sys.exit(2)


def under_virtual_screen():
    """Re-runs this script under xvfb-run when there is no X display."""
    if os.environ.get("DISPLAY") or os.environ.get("FORCENET_RENDER_NESTED"):
        return
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        fail("no X display and no xvfb-run (Debian package xvfb): VTK cannot render")
    env = dict(os.environ, FORCENET_RENDER_NESTED="1")
    command = [xvfb, "-a", "-s", "-screen 0 1280x1024x24", sys.executable, os.path.abspath(__file__)] + sys.argv[1:]
    sys.exit(subprocess.run(command, env=env).returncode)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("network")
    parser.add_argument("output")
    parser.add_argument("--size", type=int, default=800, help="picture width and height in pixels")
    args = parser.parse_args()
    if not args.output.endswith(".png"):
        fail(f"{args.output}: give a .png file name")
    if not os.path.isfile(args.network):
        fail(f"{args.network}: no such file")
    under_virtual_screen()

    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(args.network)
    reader.Update()
    data = reader.GetOutput()
    if data is None or data.GetNumberOfPoints() == 0:
        fail(f"{args.network}: VTK read no particles from it")
    for where, holder in (("particle", data.GetPointData()), ("contact", data.GetCellData())):
        for name in ("feature_h1",) + (("radius",) if where == "particle" else ()):
            if holder.GetArray(name) is None:
                fail(f"{args.network}: no {where} array {name} (write it with pd-tool vtk --features 1:5)")
    n = data.GetNumberOfPoints()
    radius = data.GetPointData().GetArray("radius")
    feature = data.GetPointData().GetArray("feature_h1")
    flat = all(abs(data.GetPoint(p)[2]) < 1e-12 for p in range(n))

    # Particles: one glyph per point, scaled by the radius, coloured per point.
    colours = vtk.vtkUnsignedCharArray()
    colours.SetName("colour")
    colours.SetNumberOfComponents(3)
    for p in range(n):
        rank = int(feature.GetValue(p))
        rgb = COLOURS[rank % len(COLOURS)] if rank >= 0 else GREY
        colours.InsertNextTuple3(*(int(255 * c) for c in rgb))
    points = vtk.vtkPolyData()
    points.SetPoints(data.GetPoints())
    scale = vtk.vtkDoubleArray()
    scale.SetName("diameter")
    for p in range(n):
        scale.InsertNextValue(2 * radius.GetValue(p))
    points.GetPointData().AddArray(scale)
    points.GetPointData().AddArray(colours)
    points.GetPointData().SetActiveScalars("diameter")
    if flat:
        shape = vtk.vtkRegularPolygonSource()
        shape.SetNumberOfSides(24)
        shape.SetRadius(0.5)
    else:
        shape = vtk.vtkSphereSource()
        shape.SetRadius(0.5)
        shape.SetThetaResolution(16)
        shape.SetPhiResolution(12)
    glyph = vtk.vtkGlyph3D()
    glyph.SetInputData(points)
    glyph.SetSourceConnection(shape.GetOutputPort())
    glyph.SetScaleModeToScaleByScalar()
    glyph.SetColorModeToColorByScalar()
    glyph.SetScaleFactor(1.0)
    glyph.Update()
    # Colour the glyphs by the per-point colour, copied to every glyph vertex.
    glyph_mapper = vtk.vtkPolyDataMapper()
    glyph_mapper.SetInputConnection(glyph.GetOutputPort())
    glyph_mapper.SetScalarModeToUsePointFieldData()
    glyph_mapper.SelectColorArray("colour")
    glyph_mapper.SetColorModeToDirectScalars()
    glyph_mapper.ScalarVisibilityOn()
    particles = vtk.vtkActor()
    particles.SetMapper(glyph_mapper)
    if flat:
        particles.SetPosition(0, 0, -0.01)  # under the contact lines
        particles.GetProperty().LightingOff()  # flat disks: the colours as given

    renderer = vtk.vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    renderer.AddActor(particles)

    # Contacts: the loops' lines thick and coloured, the rest thin and grey.
    cell_feature = data.GetCellData().GetArray("feature_h1")
    lines = data.GetLines()
    if lines is not None and lines.GetNumberOfCells() > 0:
        ids = vtk.vtkIdList()
        by_rank = {}
        lines.InitTraversal()
        k = 0
        while lines.GetNextCell(ids):
            rank = int(cell_feature.GetValue(k))
            by_rank.setdefault(rank, []).append((ids.GetId(0), ids.GetId(1)))
            k += 1
        for rank, pairs in sorted(by_rank.items()):
            cells = vtk.vtkCellArray()
            for a, b in pairs:
                cells.InsertNextCell(2)
                cells.InsertCellPoint(a)
                cells.InsertCellPoint(b)
            poly = vtk.vtkPolyData()
            poly.SetPoints(data.GetPoints())
            poly.SetLines(cells)
            mapper = vtk.vtkPolyDataMapper()
            mapper.SetInputData(poly)
            actor = vtk.vtkActor()
            actor.SetMapper(mapper)
            actor.GetProperty().LightingOff()
            if rank >= 0:
                actor.GetProperty().SetColor(*COLOURS[rank % len(COLOURS)])
                actor.GetProperty().SetLineWidth(5)
            else:
                actor.GetProperty().SetColor(0.45, 0.45, 0.45)
                actor.GetProperty().SetLineWidth(1)
            renderer.AddActor(actor)

    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(args.size, args.size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    if flat:
        renderer.GetActiveCamera().ParallelProjectionOn()
        renderer.ResetCamera()
        renderer.GetActiveCamera().Zoom(1.15)
    else:
        renderer.GetActiveCamera().Azimuth(30)
        renderer.GetActiveCamera().Elevation(20)
        renderer.ResetCamera()
    window.Render()

    image = vtk.vtkWindowToImageFilter()
    image.SetInput(window)
    image.Update()
    writer = vtk.vtkPNGWriter()
    tmp = f"{args.output}.tmp.{os.getpid()}"
    writer.SetFileName(tmp)
    writer.SetInputConnection(image.GetOutputPort())
    writer.Write()
    if writer.GetErrorCode() != 0 or not os.path.isfile(tmp) or os.path.getsize(tmp) == 0:
        if os.path.exists(tmp):
            os.unlink(tmp)
        fail(f"{args.output}: VTK could not write the picture")
    os.replace(tmp, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
