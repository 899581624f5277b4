"""Opens Peridot's outputs in ParaView itself and checks them; renders a field to a PNG.

usage (ParaView's own Python, with the build tree's peridot module on PYTHONPATH):
  PYTHONPATH=BUILD/python xvfb-run -a pvpython scripts/paraview_check.py \
      --run OUT [--run OUT3 ...] [--exodus FILE --like OUT ...] [--render OUT --field F -o PNG]

- --run OUT: opens OUT/fields.pvd (a serial run's .vtu series or a distributed run's .pvtu
  series) with ParaView's reader. Its time steps must be the frames' times that Peridot's own
  reader gives (peridot.Run(OUT).frames()), and in every frame every point array must be there
  with Peridot's name and component count, and its values must equal Peridot's exactly, node
  by node (matched by the `id` array, so a .pvtu's pieces may come in any order). The points
  are the reference positions. The number of points is run.json's "nodes".
- --exodus FILE --like OUT: opens an Exodus file (a distributed run's first file,
  fields.e.NP.0: ParaView reads the set) with ParaView's Exodus reader and checks its nodal
  variables against the VTU frames of OUT the same way, under the same names (ParaView joins
  Peridigm's displacementX, Y, Z into displacement), and its global variables against
  history.csv's row at each frame.
- --render OUT: draws --field (default damage) of OUT's last frame on the deformed points,
  coloured from 0 to the field's maximum, to -o PNG.
Prints one line per check and exits 1 at the first mismatch (naming the frame, array and node).
"""
import argparse
import json
import os
import sys

import numpy as np
from paraview import servermanager
from paraview import simple as pv
from vtk.util.numpy_support import vtk_to_numpy

import peridot


# Arrays that ParaView's readers and filters add of their own (the Exodus reader's node ids).
PARAVIEW_OWN = {"vtkOriginalIndices", "vtkCompositeIndex", "vtkBlockColors", "ids",
                "GlobalNodeId", "PedigreeNodeId", "ObjectId", "GlobalElementId",
                "PedigreeElementId"}


def fail(msg):
    print(f"paraview check: FAILED: {msg}", file=sys.stderr)
    sys.exit(1)


def point_arrays(data):
    """{name: numpy array (n,) or (n, c)} of a fetched dataset's point data, and its points."""
    pd = data.GetPointData()
    arrays = {}
    for k in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(k)
        if a is not None:
            arrays[a.GetName()] = vtk_to_numpy(a)
    pts = vtk_to_numpy(data.GetPoints().GetData()) if data.GetPoints() else np.zeros((0, 3))
    return arrays, pts


def fetch(reader, t):
    reader.UpdatePipeline(t)
    merged = pv.MergeBlocks(Input=reader)
    merged.UpdatePipeline(t)
    return servermanager.Fetch(merged)


def compare_frame(where, arrays, pts, frame, rename=lambda n: n, skip=()):
    """ParaView's arrays of one frame against Peridot's, node by node through the ids."""
    if "id" not in arrays:
        fail(f"{where}: ParaView shows no 'id' array (it has {sorted(arrays)})")
    ids = arrays["id"].astype(np.int64)
    order = np.argsort(ids, kind="stable")
    ref_ids = np.asarray(frame["id"]).astype(np.int64)
    ref_order = np.argsort(ref_ids, kind="stable")
    if not np.array_equal(ids[order], ref_ids[ref_order]):
        fail(f"{where}: ParaView's {len(ids)} node ids are not Peridot's {len(ref_ids)}")
    expected = {rename(n) for n in frame if n not in skip}
    shown = set(arrays) - PARAVIEW_OWN
    if shown != expected:
        fail(f"{where}: arrays differ: only ParaView {sorted(shown - expected)}, "
             f"only Peridot {sorted(expected - shown)}")
    for name, ref in frame.items():
        if name in skip:
            continue
        got = arrays[rename(name)]
        ref = np.asarray(ref)
        comps = 1 if ref.ndim == 1 else ref.shape[1]
        got_comps = 1 if got.ndim == 1 else got.shape[1]
        if comps != got_comps:
            fail(f"{where}: '{name}': {got_comps} components in ParaView, {comps} in Peridot")
        a, b = got[order].astype(np.float64), ref[ref_order].astype(np.float64)
        bad = np.flatnonzero(~((a == b) | (np.isnan(a) & np.isnan(b))).reshape(len(a), -1).all(1))
        if bad.size:
            k = bad[0]
            fail(f"{where}: '{name}' at node id {ref_ids[ref_order][k]}: ParaView {a[k]}, "
                 f"Peridot {b[k]}")
    if pts is not None and "reference_position" in frame:
        ref = np.asarray(frame["reference_position"])[ref_order]
        if not np.array_equal(pts[order], ref):
            fail(f"{where}: the points are not the reference positions")
    return len(ids)


def check_run(out):
    run = peridot.Run(out)
    info = json.load(open(os.path.join(out, "run.json")))
    reader = pv.OpenDataFile(os.path.join(out, "fields.pvd"))
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    frames = run.frames()
    ref_times = [t for t, _ in frames]
    if len(times) != len(ref_times) or not np.allclose(times, ref_times, rtol=1e-15, atol=0):
        fail(f"{out}: ParaView's time steps {times} are not the frames' {ref_times}")
    for k, t in enumerate(times):
        data = fetch(reader, t)
        arrays, pts = point_arrays(data)
        frame = run.frame(k)
        frame.pop("time")
        n = compare_frame(f"{out} frame {k} (t = {t:g})", arrays, pts, frame,
                          skip=("reference_position",))
        if n != info["nodes"]:
            fail(f"{out} frame {k}: {n} points, run.json says {info['nodes']} nodes")
    names = sorted(arrays)
    print(f"paraview check: {out}: {len(times)} frames of {n} points, "
          f"{len(names)} arrays ({', '.join(names)}) equal to Peridot's")


def check_exodus(path, like):
    """An Exodus file (or the first of a distributed run's files, name.e.NP.0: ParaView reads
    the set) against the VTU frames of the same run: the nodal variables node by node, and the
    global variables against history.csv's row of each frame's step."""
    run = peridot.Run(like)
    history = run.history
    reader = pv.OpenDataFile(path)
    reader.UpdatePipelineInformation()
    for prop in ("PointVariables", "GlobalVariables", "NodeSetArrayStatus", "SideSetArrayStatus"):
        if reader.GetProperty(prop) is not None:
            setattr(reader, prop, reader.GetProperty(prop).Available)
    if reader.GetProperty("GenerateGlobalNodeIdArray") is not None:
        reader.GenerateGlobalNodeIdArray = 0
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    frames = run.frames()
    if len(times) != len(frames) or not np.allclose(times, [t for t, _ in frames], rtol=1e-15,
                                                    atol=0):
        fail(f"{path}: time steps {times}, the VTU frames' {[t for t, _ in frames]}")
    for k, t in enumerate(times):
        data = fetch(reader, t)
        arrays, _ = point_arrays(data)
        frame = run.frame(k)
        frame.pop("time")
        compare_frame(f"{path} step {k}", arrays, None, frame, skip=("reference_position",))
        fd = data.GetFieldData()
        globals_ = {fd.GetArray(g).GetName(): vtk_to_numpy(fd.GetArray(g))
                    for g in range(fd.GetNumberOfArrays()) if fd.GetArray(g) is not None}
        row = np.flatnonzero(np.asarray(history["time"]) == t)
        if not row.size:  # a frame between history rows (fields.every not a multiple)
            continue
        for col, values in history.items():
            # ParaView joins NAME_x, NAME_y, NAME_z into one 3-component NAME.
            base, comp = col, None
            if col not in globals_ and col[-2:] in ("_x", "_y", "_z") and col[:-2] in globals_:
                base, comp = col[:-2], "xyz".index(col[-1])
            if base not in globals_:
                fail(f"{path} step {k}: no global variable '{col}' (it has {sorted(globals_)})")
            got = np.asarray(globals_[base])
            got = got.reshape(got.shape[0], -1) if got.ndim else got.reshape(1, 1)
            # One tuple: the current step's; one a time step: this step's.
            value = got[k if got.shape[0] == len(times) and len(times) > 1 else -1,
                        comp if comp is not None else 0]
            if value != values[row[-1]]:
                fail(f"{path} step {k}: global '{col}' {value}, history.csv {values[row[-1]]}")
    print(f"paraview check: {path}: {len(times)} time steps, nodal and global variables equal "
          f"to {like}'s frames and history")


def render(out, field, png, width=1200):
    """The last frame's field on the deformed points, seen along -z (parallel projection),
    framed to the body's extent with a colour bar and the time."""
    reader = pv.OpenDataFile(os.path.join(out, "fields.pvd"))
    reader.UpdatePipelineInformation()
    t = reader.TimestepValues[-1] if reader.TimestepValues else 0.0
    warp = pv.WarpByVector(Input=reader, Vectors=["POINTS", "displacement"], ScaleFactor=1.0)
    warp.UpdatePipeline(t)
    x0, x1, y0, y1, z0, z1 = warp.GetDataInformation().GetBounds()
    dx, dy = max(x1 - x0, 1e-30), max(y1 - y0, 1e-30)
    height = int(min(max(width * dy / dx * 1.25, 300), 2 * width))
    view = pv.CreateView("RenderView")
    view.ViewSize = [width, height]
    view.ViewTime = t
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    shown = pv.Show(warp, view)
    shown.SetRepresentationType("Points")
    shown.PointSize = max(2, int(width / 400))
    pv.ColorBy(shown, ("POINTS", field))
    lut = pv.GetColorTransferFunction(field)
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lo, hi = warp.PointData[field].GetRange()
    lut.RescaleTransferFunction(0.0, hi if hi > 0 else 1.0)
    shown.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(lut, view)
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.Title = field
    bar.ComponentTitle = ""
    bar.WindowLocation = "Any Location"
    bar.Orientation = "Vertical"
    bar.Position = [0.90, 0.15]
    bar.ScalarBarLength = 0.7
    label = pv.Text(Text=f"{field}, t = {t * 1e6:.1f} µs" if t < 1e-2 else f"{field}, t = {t:g}")
    text = pv.Show(label, view)
    text.Color = [0, 0, 0]
    text.WindowLocation = "Upper Center"
    text.FontSize = 14
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = [0.5 * (x0 + x1) + 0.04 * dx, 0.5 * (y0 + y1), 0.5 * (z0 + z1)]
    view.CameraPosition = [0.5 * (x0 + x1) + 0.04 * dx, 0.5 * (y0 + y1), z1 + 10 * max(dx, dy)]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelScale = 0.5 * max(dy * 1.25, dx * 1.2 * height / width)
    pv.SaveScreenshot(png, view, ImageResolution=[width, height])
    print(f"paraview check: rendered {field} of {out} at t = {t:g} to {png}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="append", default=[])
    ap.add_argument("--exodus", action="append", default=[])
    ap.add_argument("--like", action="append", default=[])
    ap.add_argument("--render")
    ap.add_argument("--field", default="damage")
    ap.add_argument("-o", "--output", default="render.png")
    ap.add_argument("--width", type=int, default=1200, help="the picture's width in pixels")
    args = ap.parse_args()
    for out in args.run:
        check_run(out)
    if len(args.exodus) != len(args.like):
        ap.error("each --exodus needs its --like (the run whose VTU frames it is compared with)")
    for path, like in zip(args.exodus, args.like):
        check_exodus(path, like)
    if args.render:
        render(args.render, args.field, args.output, args.width)


if __name__ == "__main__":
    main()
