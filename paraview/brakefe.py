#!/usr/bin/env pvpython
"""Open a brakefe result folder in ParaView with sensible defaults.

Command line (offscreen, e.g. in CI):
    xvfb-run -a pvpython paraview/brakefe.py RESULT_DIR [--screenshot out.png]
        [--series result|stress] [--array temperature_C] [--time T] [--size 1600x900]
In the ParaView GUI: View > Python Shell > Run Script (it asks for nothing; set
RESULT_DIR in the environment: BRAKEFE_RESULT=/path/to/result), or add it as a macro
(Macros > Import new macro).

What it sets up, from the result's summary.json:
  - the `.pvd` series (result.pvd, or stress.pvd with --series stress), at the last time;
  - a Calculator array `temperature_C` = temperature - 273.15, coloured with a colour bar
    (any other point array with --array; the bar shows the unit stored with the array);
  - NonlinearSubdivisionLevel = 2 on every display, so Quad8/Hex20 edges and the colour
    field are drawn curved/quadratic instead of as straight-sided linear cells;
  - axisymmetric strip (grid (x, y, z) = (r, axial, 0)): Extract Surface, then
    Rotational Extrusion about the y (axial) axis, 360 deg, into the full disc;
  - planar strip: the axial (y) coordinate scaled so the strip is 1/4 as deep as it is
    wide (a 3 mm x 85 mm strip is otherwise a sliver); the scale is in the view title;
  - sector: shown as is, seen from the friction face (z = 0);
  - mesh (an imported 3D mesh): shown as is, seen obliquely from below z = 0;
  - colours unlit (Ambient 1, Diffuse 0), so the colour bar reads true on every face.
"""

import json
import os
import sys

from paraview import simple, servermanager


def parse(argv):
    opts = {"dir": os.environ.get("BRAKEFE_RESULT"), "screenshot": None, "series": "result",
            "array": "temperature_C", "time": None, "size": (1600, 900)}
    it = iter(argv[1:])
    for a in it:
        if a == "--screenshot":
            opts["screenshot"] = next(it)
        elif a == "--series":
            opts["series"] = next(it)
        elif a == "--array":
            opts["array"] = next(it)
        elif a == "--time":
            opts["time"] = float(next(it))
        elif a == "--size":
            w, h = next(it).lower().split("x")
            opts["size"] = (int(w), int(h))
        elif a.startswith("-"):
            raise SystemExit(f"brakefe.py: unknown option {a}\n{__doc__}")
        else:
            opts["dir"] = a
    if not opts["dir"]:
        raise SystemExit(__doc__)
    return opts


def load_summary(result_dir):
    path = os.path.join(result_dir, "summary.json")
    if not os.path.isfile(path):
        return {}
    with open(path) as fh:
        return json.load(fh)


def build_pipeline(result_dir, series, summary):
    """Reader -> [transform / extrusion] -> Calculator; returns (last source, title)."""
    pvd = os.path.join(result_dir, f"{series}.pvd")
    if not os.path.isfile(pvd):
        raise SystemExit(f"brakefe.py: {pvd} not found")
    reader = simple.PVDReader(registrationName=f"{series}.pvd", FileName=pvd)
    reader.UpdatePipelineInformation()
    src, title = reader, summary.get("case", os.path.basename(os.path.normpath(result_dir)))
    model, geometry = summary.get("model"), summary.get("geometry")
    if model == "strip2d" and geometry == "axisymmetric":
        surf = simple.ExtractSurface(registrationName="ExtractSurface", Input=src)
        # Rotational Extrusion works on polygonal data only, hence Extract Surface.
        ext = simple.RotationalExtrusion(registrationName="FullDisc", Input=surf)
        ext.RotationAxis = [0.0, 1.0, 0.0]
        ext.Angle = 360.0
        ext.Resolution = 96
        ext.Capping = 1
        src, title = ext, title + " (axisymmetric strip revolved to the full disc)"
    elif model == "strip2d":
        reader.UpdatePipeline()
        b = servermanager.Fetch(reader).GetBounds()
        width, depth = b[1] - b[0], b[3] - b[2]
        scale = max(1.0, 0.25 * width / depth) if depth > 0 else 1.0
        tr = simple.Transform(registrationName="DepthScaled", Input=src)
        tr.Transform.Scale = [1.0, scale, 1.0]
        src, title = tr, title + f" (planar strip, depth scaled x{scale:.3g})"
    calc = simple.Calculator(registrationName="Celsius", Input=src)
    calc.ResultArrayName = "temperature_C"
    calc.Function = "temperature - 273.15"
    return reader, calc, title


def array_unit(reader, name):
    """The UNITS_LABEL brakefe stores with point array `name` (e.g. Pa), or None."""
    from vtkmodules.vtkCommonCore import vtkDataArray

    a = servermanager.Fetch(reader).GetPointData().GetArray(name)
    if a is None or not a.GetInformation().Has(vtkDataArray.UNITS_LABEL()):
        return None
    return a.GetInformation().Get(vtkDataArray.UNITS_LABEL())


# Camera direction (from the focal point) and view-up per model: the friction face is
# depth 0 (strip y = 0, sector z = 0), so 3D views look at it from the outside.
CAMERA = {
    "strip2d/planar": ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    "strip2d/axisymmetric": ([0.5, -0.9, 0.6], [0.0, 1.0, 0.0]),
    "sector3d": ([0.3, -0.4, -1.0], [0.0, -1.0, 0.0]),
    # an imported 3D mesh: seen obliquely from below z = 0 (the seed's outboard face)
    "mesh": ([0.5, -0.6, -1.0], [0.0, 0.0, 1.0]),
}


def show(reader, src, opts, title, summary):
    view = simple.GetActiveViewOrCreate("RenderView")
    view.ViewSize = list(opts["size"])
    view.OrientationAxesVisibility = 1
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    t = opts["time"] if opts["time"] is not None else times[-1]
    view.ViewTime = t
    simple.GetAnimationScene().AnimationTime = t
    disp = simple.Show(src, view)
    disp.NonlinearSubdivisionLevel = 2
    # Unlit colours: with the default light the hottest (white) band of a face turned
    # away from the headlight renders grey, which reads as a cooler temperature.
    disp.Ambient = 1.0
    disp.Diffuse = 0.0
    simple.ColorBy(disp, ("POINTS", opts["array"]))
    disp.RescaleTransferFunctionToDataRange(True, False)
    disp.SetScalarBarVisibility(view, True)
    lut = simple.GetColorTransferFunction(opts["array"])
    lut.ApplyPreset("Black-Body Radiation", True)
    bar = simple.GetScalarBar(lut, view)
    unit = "°C" if opts["array"] == "temperature_C" else array_unit(reader, opts["array"])
    bar.Title = opts["array"] + (f" [{unit}]" if unit else "")
    bar.ComponentTitle = ""
    text = simple.Text(registrationName="Title")
    text.Text = f"{title}   t = {t:.4g} s"
    tdisp = simple.Show(text, view)
    tdisp.FontSize = 14
    tdisp.WindowLocation = "Upper Center"
    key = summary.get("model", "")
    if key == "strip2d":
        key += "/" + str(summary.get("geometry"))
    direction, up = CAMERA.get(key, ([0.6, 0.8, 1.0], [0.0, 1.0, 0.0]))
    if key == "strip2d/planar":
        view.InteractionMode = "2D"
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraPosition = direction
    view.CameraViewUp = up
    simple.ResetCamera(view)
    simple.Render(view)
    return view


def main(argv):
    opts = parse(argv)
    summary = load_summary(opts["dir"])
    reader, src, title = build_pipeline(opts["dir"], opts["series"], summary)
    view = show(reader, src, opts, title, summary)
    if opts["screenshot"]:
        simple.SaveScreenshot(opts["screenshot"], view, ImageResolution=list(opts["size"]))
        print(f"brakefe.py: wrote {opts['screenshot']}")


if __name__ == "__main__":
    main(sys.argv if len(sys.argv) > 1 or "BRAKEFE_RESULT" not in os.environ else [sys.argv[0]])
