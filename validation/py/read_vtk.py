#!/usr/bin/env python3
"""Independent reader for brakefe's VTK output (meshio), printing a JSON summary.

Usage:
    python3 read_vtk.py FILE.vtu [--full]
    python3 read_vtk.py FILE.pvd [--full]

For a .vtu prints
    {"points": n, "bounds": {"min": [..], "max": [..]},
     "cells": {meshio-type: count}, "cell_vtk_ids": {meshio-type: vtk-id},
     "point_data": {name: {"components": c, "min": .., "max": ..}},
     "cell_data":  {name: {"components": c, "min": .., "max": ..}},
     "cell_data_dtypes": {name: numpy dtype},
     "field_data": {name: [values]}}
brakefe writes binary appended raw data with zlib compression by default; meshio reads
that and every other variant brakefe offers (inline base64, uncompressed).
With --full it adds "coordinates" (list of [x, y, z]), "connectivity"
({meshio-type: [[i, ...], ...]}) and "connectivity_dtypes" ({meshio-type: numpy dtype})
so callers can check node order and that indices stay integers.

For a .pvd prints {"entries": [{"timestep": t, "part": p, "file": f, "vtu": {...}}]}
where each file is resolved relative to the .pvd's directory.

Exit status: 0 on success, 2 if a file is missing or unreadable, 3 if meshio or
numpy is not installed (python3 -m pip install meshio numpy). Requires meshio >= 5.
"""

import json
import math
import os
import sys
import xml.etree.ElementTree as ET


def fail(code, message):
    print(f"read_vtk.py: {message}", file=sys.stderr)
    sys.exit(code)


try:
    import meshio
    import numpy as np
except ImportError as exc:  # pragma: no cover - depends on the machine
    fail(3, f"{exc}; install with: python3 -m pip install meshio numpy")


def finite_or_none(x):
    x = float(x)
    return x if math.isfinite(x) else None


def array_summary(arr):
    arr = np.asarray(arr, dtype=float)
    comps = 1 if arr.ndim <= 1 else int(np.prod(arr.shape[1:]))
    if arr.size == 0:
        return {"components": comps, "min": None, "max": None}
    return {
        "components": comps,
        "min": finite_or_none(arr.min()),
        "max": finite_or_none(arr.max()),
    }


def vtk_id(cell_type):
    table = getattr(getattr(meshio, "_vtk_common", None), "meshio_to_vtk_type", {})
    return table.get(cell_type)


def summarize_vtu(path, full):
    if not os.path.isfile(path):
        fail(2, f"{path}: no such file")
    try:
        # The format reader raises; meshio.read() would print and sys.exit(1) itself.
        mesh = meshio.vtu.read(path)
    except (Exception, SystemExit) as exc:  # meshio raises many different types
        fail(2, f"{path}: cannot read: {type(exc).__name__}: {exc}")
    pts = np.asarray(mesh.points, dtype=float)
    cells, ids = {}, {}
    for block in mesh.cells:
        cells[block.type] = cells.get(block.type, 0) + len(block.data)
        ids[block.type] = vtk_id(block.type)
    out = {
        "points": int(len(pts)),
        "bounds": {
            "min": [finite_or_none(v) for v in pts.min(axis=0)] if len(pts) else [],
            "max": [finite_or_none(v) for v in pts.max(axis=0)] if len(pts) else [],
        },
        "cells": cells,
        "cell_vtk_ids": ids,
        "point_data": {k: array_summary(v) for k, v in mesh.point_data.items()},
        "cell_data": {
            k: array_summary(np.concatenate([np.asarray(b) for b in blocks]))
            for k, blocks in mesh.cell_data.items()
        },
        "cell_data_dtypes": {
            k: str(np.asarray(blocks[0]).dtype) for k, blocks in mesh.cell_data.items()
        },
        "field_data": {
            k: [finite_or_none(x) for x in np.asarray(v, dtype=float).ravel()]
            for k, v in mesh.field_data.items()
        },
    }
    if full:
        out["coordinates"] = pts.tolist()
        conn = {}
        for block in mesh.cells:
            conn.setdefault(block.type, []).extend(np.asarray(block.data).tolist())
        out["connectivity"] = conn
        out["connectivity_dtypes"] = {b.type: str(np.asarray(b.data).dtype) for b in mesh.cells}
    return out


def summarize_pvd(path, full):
    if not os.path.isfile(path):
        fail(2, f"{path}: no such file")
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        fail(2, f"{path}: cannot parse: {exc}")
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail(2, f"{path}: not a VTK Collection file")
    base = os.path.dirname(os.path.abspath(path))
    entries = []
    for ds in root.iter("DataSet"):
        file = ds.get("file")
        if file is None:
            fail(2, f"{path}: DataSet without file attribute")
        try:
            t = float(ds.get("timestep", "0"))
        except ValueError:
            fail(2, f"{path}: bad timestep {ds.get('timestep')!r}")
        entries.append(
            {
                "timestep": t,
                "part": ds.get("part"),
                "file": file,
                "vtu": summarize_vtu(os.path.join(base, file), full),
            }
        )
    return {"entries": entries}


def main(argv):
    args = [a for a in argv[1:] if a != "--full"]
    full = "--full" in argv[1:]
    if len(args) != 1:
        fail(1, "usage: read_vtk.py FILE.vtu|FILE.pvd [--full]")
    path = args[0]
    ext = os.path.splitext(path)[1].lower()
    if ext == ".vtu":
        result = summarize_vtu(path, full)
    elif ext == ".pvd":
        result = summarize_pvd(path, full)
    else:
        fail(1, f"{path}: expected a .vtu or .pvd file")
    json.dump(result, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main(sys.argv)
