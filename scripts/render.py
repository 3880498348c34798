"""Pictures of a snapcap VTK directory, drawn by ParaView: the revolved cap at its
stress-free state and at the first fold (the snap), side by side, coloured by the
von Mises stress (solid, MPa) or the meridional bending moment M_s (shell, N mm/mm).

    xvfb-run -a pvbatch scripts/render.py VTK_DIR [OUT_DIR]
    snapcap render VTK_DIR [--out OUT_DIR]        (the same script, embedded)

VTK_DIR is what `snapcap solid --vtk`, `snapcap shell --vtk` or the demo wrote:
reference.vtu + fold.vtu (solid), shell_surface_reference.vtu + shell_surface_fold.vtu
(shell). Writes OUT_DIR/render_solid.png and/or OUT_DIR/render_shell.png (OUT_DIR
defaults to VTK_DIR). The solid's section is revolved through 270 degrees so that the
cut shows the stress through the thickness; the shell's surface is drawn whole.

Prints one JSON object on stdout: the pictures (file, each state's kappa from the
pieces' field data, the colour range) and every .pvd series in VTK_DIR as ParaView reads
it (its number of time steps, and whether its times strictly increase in file order).
Exits with 1 when a series' times do not increase or a picture could not be drawn.
"""

import glob
import json
import os
import sys

from paraview import servermanager as sm
from paraview.simple import (
    AssignViewToLayout,
    Calculator,
    Clip,
    ColorBy,
    CreateLayout,
    CreateView,
    ExtractSurface,
    FeatureEdges,
    GetColorTransferFunction,
    GetScalarBar,
    PVDReader,
    RotationalExtrusion,
    SaveScreenshot,
    Show,
    Text,
    Transform,
    WarpByVector,
    XMLUnstructuredGridReader,
)

WIDTH, HEIGHT = 1600, 760


def field_value(source, name):
    """A one-value field-data array of a reader's output (None when absent)."""
    data = sm.Fetch(source)
    array = data.GetFieldData().GetArray(name)
    return None if array is None else array.GetValue(0)


def point_range(source, name):
    source.UpdatePipeline()
    info = source.PointData.GetArray(name)
    return None if info is None else info.GetRange()


def solid_pieces(reader):
    """The deformed section (the solid's points are the reference ones, with the
    displacement as a field) revolved through 270 degrees about z, and its two cut
    faces."""
    reader = WarpByVector(Input=reader)
    reader.Vectors = ["POINTS", "displacement"]
    reader.ScaleFactor = 1.0
    outline = FeatureEdges(Input=ExtractSurface(Input=reader))
    outline.BoundaryEdges = 1
    outline.FeatureEdges = 0
    outline.NonManifoldEdges = 0
    outline.ManifoldEdges = 0
    body = RotationalExtrusion(Input=outline)
    body.Resolution = 72
    body.Angle = 270.0
    body.Capping = 0
    end = Transform(Input=reader)
    end.Transform.Rotate = [0.0, 0.0, 270.0]
    return [body, reader, end]


def shell_pieces(reader):
    """The revolved surface with the quadrant x > 0, y < 0 cut away (270 degrees, like
    the solid), so that the meridian's profile shows."""
    keep = Calculator(Input=reader)
    keep.ResultArrayName = "keep"
    keep.Function = "max(-coordsX, coordsY)"
    cut = Clip(Input=keep)
    cut.ClipType = "Scalar"
    cut.Scalars = ["POINTS", "keep"]
    cut.Value = 0.0
    cut.Invert = 0
    return [cut]


def draw(kind, files, field, title, out):
    """Two views (reference | fold) of the states in `files`, coloured by `field`."""
    readers = [XMLUnstructuredGridReader(FileName=[f]) for f in files]
    ranges = [point_range(r, field) for r in readers]
    if any(r is None for r in ranges):
        raise RuntimeError(f"{files}: no point field {field}")
    lo = min(r[0] for r in ranges)
    hi = max(r[1] for r in ranges)
    if abs(lo) < 1e-9 * abs(hi):
        lo = 0.0  # a stress-free state's round-off
    if hi <= lo:
        hi = lo + 1e-12
    lut = GetColorTransferFunction(field)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(lo, hi)
    lut.AutomaticRescaleRangeMode = "Never"
    layout = CreateLayout(f"snapcap {kind}")
    kappas = []
    for i, (reader, name) in enumerate(zip(readers, ("reference", "fold"))):
        view = CreateView("RenderView")
        view.ViewSize = [WIDTH // 2, HEIGHT]
        view.Background = [1.0, 1.0, 1.0]
        try:
            view.UseColorPaletteForBackground = 0
        except AttributeError:
            pass
        view.OrientationAxesVisibility = 1
        AssignViewToLayout(view=view, layout=layout, hint=i)
        pieces = solid_pieces(reader) if kind == "solid" else shell_pieces(reader)
        for p in pieces:
            d = Show(p, view)
            ColorBy(d, ("POINTS", field))
            d.LookupTable = lut
        kappa = field_value(reader, "kappa")
        kappa_r = field_value(reader, "kappa_R")
        kappas.append(kappa)
        label = name if kappa_r is None else f"{name}: kappa R = {kappa_r:.4g}"
        t = Text(Text=f"{title}\n{label}")
        td = Show(t, view)
        td.Color = [0.0, 0.0, 0.0]
        td.FontSize = 22
        td.WindowLocation = "Upper Left Corner"
        if i == 1:
            bar = GetScalarBar(lut, view)
            bar.Title = LEGEND[field]
            bar.ComponentTitle = ""
            bar.TitleColor = [0.0, 0.0, 0.0]
            bar.LabelColor = [0.0, 0.0, 0.0]
            bar.TitleFontSize = 20
            bar.LabelFontSize = 18
            bar.Orientation = "Horizontal"
            bar.WindowLocation = "Lower Center"
            bar.ScalarBarLength = 0.6
            bar.RangeLabelFormat = "%-#6.3g"
            bar.Visibility = 1
        view.CameraPosition = [1.6, -2.4, 0.9]
        view.CameraFocalPoint = [0.0, 0.0, 0.0]
        view.CameraViewUp = [0.0, 0.0, 1.0]
        view.ResetCamera()
        cam = view.GetActiveCamera()
        cam.Zoom(1.25)
    # ColorBy rescales the table to the data shown last: one range for both states.
    lut.RescaleTransferFunction(lo, hi)
    SaveScreenshot(out, layout, ImageResolution=[WIDTH, HEIGHT])
    return {"file": out, "field": field, "range": [lo, hi], "kappa": kappas}


LEGEND = {"von_mises": "von Mises stress (MPa)", "M_s": "M_s (N mm/mm)"}


def series(vtk_dir):
    found = {}
    for pvd in sorted(glob.glob(os.path.join(vtk_dir, "*.pvd"))):
        times = list(PVDReader(FileName=pvd).TimestepValues or [])
        with open(pvd) as f:
            in_file = [
                float(line.split('timestep="')[1].split('"')[0])
                for line in f
                if 'timestep="' in line
            ]
        increasing = all(b > a for a, b in zip(in_file, in_file[1:]))
        found[os.path.basename(pvd)] = {
            "steps": len(in_file),
            "paraview_steps": len(times),
            "strictly_increasing": increasing,
        }
    return found


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    vtk_dir = argv[1]
    out_dir = argv[2] if len(argv) > 2 else vtk_dir
    os.makedirs(out_dir, exist_ok=True)
    pictures = []
    ok = True
    jobs = [
        ("solid", ["reference.vtu", "fold.vtu"], "von_mises", "solid: von Mises stress"),
        (
            "shell",
            ["shell_surface_reference.vtu", "shell_surface_fold.vtu"],
            "M_s",
            "shell: bending moment M_s",
        ),
    ]
    for kind, names, field, title in jobs:
        files = [os.path.join(vtk_dir, n) for n in names]
        if not all(os.path.exists(f) for f in files):
            continue
        try:
            pictures.append(
                draw(kind, files, field, title, os.path.join(out_dir, f"render_{kind}.png"))
            )
        except Exception as e:  # report and go on with the other model
            ok = False
            pictures.append({"file": None, "kind": kind, "error": str(e)})
    found = series(vtk_dir)
    ok = ok and all(s["strictly_increasing"] for s in found.values())
    if not pictures:
        ok = False
    print(json.dumps({"pictures": pictures, "series": found}))
    return 0 if ok else 1


if __name__ == "__main__":
    code = main(sys.argv)
    sys.stdout.flush()
    sys.stderr.flush()
    # Leave without ParaView's teardown: under Xvfb, destroying several render views'
    # GL contexts fails (GLXBadContext) after every picture has been written, and that
    # would turn a complete run into a failed one.
    os._exit(code)
