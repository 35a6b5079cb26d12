"""Open a sandfish run in ParaView and render it: grains as spheres scaled
by their radius and coloured by speed, the body (swimmer or rod) coloured by
segment, the container's walls as a wireframe. Run with ParaView's Python
(a display is needed: a desktop, or on a headless machine `Xvfb :99 -noreset &`
and DISPLAY=:99; -noreset, or pvpythons run one after another can catch Xvfb
resetting and abort with "bad X server connection"):

    pvpython scripts/paraview_state.py RUN_DIR [--time T] [--png out.png] [--size 1600 900]
                                               [--reader default|legacy] [--report counts.json]

Writes RUN_DIR/paraview.png by default. --report writes what was loaded
(grain points, body cells, time steps) as JSON, which tests/cli/test_paraview.py
checks. In the ParaView GUI the same is: File > Open run.xmf (the default
Xdmf3 reader), then Glyph (Sphere, Scale Array radius, Scale Factor 2) on the
grains block and Color By segment on the body block.
"""
import argparse
import json
import os

from paraview import simple as pv

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("run")
ap.add_argument("--time", type=float, default=None, help="time to show (default: the last)")
ap.add_argument("--png", default=None)
ap.add_argument("--size", type=int, nargs=2, default=[1600, 900])
ap.add_argument("--reader", choices=["default", "legacy"], default="default")
ap.add_argument("--report", default=None)
a = ap.parse_args()

xmf = os.path.abspath(os.path.join(a.run, "run.xmf"))


def blocks_of(reader, t):
    """(name or index, points, cells, has radius, has segment) of each leaf."""
    reader.UpdatePipeline(t)
    data = pv.servermanager.Fetch(reader)
    out = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        b, md = it.GetCurrentDataObject(), it.GetCurrentMetaData()
        name = md.Get(data.NAME()) if md.Has(data.NAME()) else str(it.GetCurrentFlatIndex())
        out.append((name.split("[")[0], b.GetNumberOfPoints(), b.GetNumberOfCells(),
                    bool(b.GetPointData().GetArray("radius")),
                    bool(b.GetCellData().GetArray("segment"))))
        it.GoToNextItem()
    return out


# What the chosen reader loads (the default Xdmf3 reader puts the grains, the
# body and the walls into pieces of one block; the legacy reader names them).
reader = pv.OpenDataFile(xmf) if a.reader == "default" else pv.XDMFReader(FileNames=[xmf])
times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
t = times[-1] if a.time is None else min(times, key=lambda x: abs(x - a.time))
loaded = blocks_of(reader, t)
grains = next((x for x in loaded if x[3]), None)
body = next((x for x in loaded if x[4]), None)
walls = next((x for x in loaded if not x[3] and not x[4] and x[2] == 5), None)

# The picture: from the legacy reader, whose blocks can be styled apart.
named = reader if a.reader == "legacy" else pv.XDMFReader(FileNames=[xmf])
named.UpdatePipeline(t)
parts = {x[0] for x in blocks_of(named, t)}

view = pv.CreateView("RenderView")
view.ViewSize = a.size
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.ViewTime = t

def block(name):
    return pv.ExtractBlock(Input=named, Selectors=[f"/Root/{name}"])


if "grains" in parts:
    speed = pv.Calculator(Input=block("grains"), ResultArrayName="speed",
                          Function="mag(velocity)")
    glyph = pv.Glyph(Input=speed, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the sphere source has diameter 1
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 12
    glyph.GlyphType.PhiResolution = 8
    d = pv.Show(glyph, view)
    pv.ColorBy(d, ("POINTS", "speed"))
    d.SetScalarBarVisibility(view, True)
for name in ("swimmer", "rod"):
    if name in parts:
        d = pv.Show(block(name), view)
        pv.ColorBy(d, ("CELLS", "segment"))
        d.LookupTable.ApplyPreset("Rainbow Uniform", True)
if "container" in parts:
    d = pv.Show(block("container"), view)
    d.SetRepresentationType("Wireframe")
    d.AmbientColor = d.DiffuseColor = [0.3, 0.3, 0.3]

view.CameraPosition = [0.5, -0.6, 0.5]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
png = a.png or os.path.join(a.run, "paraview.png")
pv.SaveScreenshot(png, view, ImageResolution=a.size)
print(f"{png}: t = {t:g} s, {len(times)} time steps, "
      f"{grains[1] if grains else 0} grains, {body[2] if body else 0} body triangles")
if a.report:
    with open(a.report, "w") as f:
        json.dump({"times": len(times), "grain_points": grains[1] if grains else 0,
                   "body_cells": body[2] if body else 0, "wall_cells": walls[2] if walls else 0,
                   "png": png}, f)
