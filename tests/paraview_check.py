"""Opens a wgsph run's series in ParaView (pvpython, headless under xvfb-run): the particle
.pvd and the surface-mesh .pvd each load with every time step, hold points (and the mesh
triangles), and render to an image.

Usage: xvfb-run -a pvpython paraview_check.py OUT NAME EXPECTED_FRAMES

Exits non-zero with a message on a problem.
"""
import os
import sys

from paraview import simple


def fail(message):
    print(f"paraview check: {message}", file=sys.stderr)
    sys.exit(1)


def check_series(path, expected, needs_cells):
    if not os.path.exists(path):
        fail(f"{path} is missing")
    reader = simple.OpenDataFile(path)
    if reader is None:
        fail(f"ParaView has no reader for {path}")
    times = list(reader.TimestepValues) if reader.TimestepValues else []
    if len(times) != expected:
        fail(f"{path}: {len(times)} time steps, expected {expected}")
    for t in times:
        reader.UpdatePipeline(t)
        info = reader.GetDataInformation()
        if info.GetNumberOfPoints() == 0:
            fail(f"{path} at t = {t}: no points")
        if needs_cells and info.GetNumberOfCells() == 0:
            fail(f"{path} at t = {t}: no cells")
    print(f"{path}: {len(times)} time steps, {info.GetNumberOfPoints()} points, "
          f"{info.GetNumberOfCells()} cells at the last")
    return reader


def main():
    out, name, expected = sys.argv[1], sys.argv[2], int(sys.argv[3])
    particles = check_series(os.path.join(out, f"{name}.pvd"), expected, False)
    if "pressure" not in particles.PointData.keys():
        fail(f"{name}.pvd has no pressure array: {particles.PointData.keys()}")
    surface = check_series(os.path.join(out, f"{name}_surface.pvd"), expected, True)
    view = simple.CreateRenderView()
    view.ViewSize = [320, 240]
    simple.Show(surface, view)
    simple.ResetCamera(view)
    image = os.path.join(out, "paraview.png")
    simple.SaveScreenshot(image, view)
    if not os.path.exists(image) or os.path.getsize(image) == 0:
        fail(f"no screenshot at {image}")
    print(f"rendered {image}")


main()
