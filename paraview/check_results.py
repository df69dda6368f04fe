#!/usr/bin/env pvpython
"""Check brakefe result directories the way ParaView (5.11) sees them.

Usage:
    xvfb-run -a pvpython paraview/check_results.py RESULT_DIR... [--tol KELVIN]

For every RESULT_DIR it runs these checks and prints one line per check,
`PASS`, `FAIL` or `SKIP`, with the reason:

  arrays     every file of each .pvd has the same point and cell array names
             (ParaView shows an array missing at some times as zeros / grey and
             drops it in filters);
  time       each .vtu's `TimeValue` field data equals its .pvd timestep, and the
             files opened as a group without the .pvd get the same times;
  tensor     a `stress` array has 6 components named XX YY ZZ XY YZ XZ;
  units      every point/cell array carries a UNITS_LABEL information key;
  probes     at each probe of summary.json and every time of result.pvd, the
             temperature interpolated with VTK's own shape functions of the cell
             ParaView read (inverse map solved to 1e-13) equals history.csv to --tol
             (default 1e-6 K): node order, values and times as ParaView sees them;
  paraview_probe  ProbeLocation at each time and PlotDataOverTime over all times
             (what a user clicks) agree with history.csv to 2e-3 K. They cannot do
             1e-6 K on Hex20: VTK stops the quadratic hexahedron's inverse map at a
             parametric step of 1e-3 (measured 9.1e-4 K on the default sector); on
             Quad8 they agree to ~1e-7 K.
             A probe exactly on the grid's upper boundary is not found by
             ProbeLocation at all and is moved inward by 1e-7 of the extent;
  stress_history  stress_history.csv (when present) has no empty cells;
  modes      files of a modes .pvd carry a `frequency_hz` field data > 0.

Probe locations come from summary.json `probes[i].location`: the strip writes
(r, x) and its grid uses (x, y, z) = (r, x, 0); the sector writes (x, y, z).

Exit status 0 when nothing FAILs, 1 otherwise, 2 on bad usage.
"""

import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

from paraview import simple, servermanager
from vtkmodules.vtkCommonCore import reference, vtkDataArray
from vtkmodules.vtkCommonDataModel import vtkCellLocator

TENSOR = ["XX", "YY", "ZZ", "XY", "YZ", "XZ"]


class Report:
    def __init__(self):
        self.failed = 0

    def line(self, status, check, where, message):
        if status == "FAIL":
            self.failed += 1
        print(f"{status:4} {check:14} {where}: {message}", flush=True)


def pvd_entries(pvd):
    """[(time, absolute file)] of a .pvd in file order."""
    root = ET.parse(pvd).getroot()
    base = os.path.dirname(os.path.abspath(pvd))
    return [
        (float(ds.get("timestep", "0")), os.path.join(base, ds.get("file")))
        for ds in root.iter("DataSet")
    ]


def read_vtu(path):
    """The dataset of one .vtu as ParaView's XML reader returns it."""
    reader = simple.XMLUnstructuredGridReader(FileName=[path])
    reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    simple.Delete(reader)
    return data


def arrays_of(attrs):
    return {attrs.GetArray(i).GetName(): attrs.GetArray(i) for i in range(attrs.GetNumberOfArrays())}


def check_series(report, pvd):
    """arrays, time, tensor, units, modes checks on one .pvd; returns its datasets."""
    name = os.path.basename(pvd)
    entries = pvd_entries(pvd)
    if not entries:
        report.line("FAIL", "arrays", name, "collection has no DataSet")
        return []
    datasets = [(t, f, read_vtu(f)) for t, f in entries]
    first_t, first_f, first = datasets[0]
    want_p = sorted(arrays_of(first.GetPointData()))
    want_c = sorted(arrays_of(first.GetCellData()))
    bad = []
    for t, f, d in datasets:
        got_p, got_c = sorted(arrays_of(d.GetPointData())), sorted(arrays_of(d.GetCellData()))
        if got_p != want_p or got_c != want_c:
            missing = sorted(set(want_p + want_c) - set(got_p + got_c))
            extra = sorted(set(got_p + got_c) - set(want_p + want_c))
            bad.append(f"t={t:g} {os.path.basename(f)}: missing {missing}, extra {extra}")
    if bad:
        report.line("FAIL", "arrays", name, f"{len(bad)} of {len(datasets)} files differ from "
                    f"{os.path.basename(first_f)} ({want_p}); first: {bad[0]}")
    else:
        report.line("PASS", "arrays", name, f"{len(datasets)} files, point {want_p}, cell {want_c}")

    bad = []
    for t, f, d in datasets:
        tv = d.GetFieldData().GetArray("TimeValue")
        if tv is None:
            bad.append(f"{os.path.basename(f)}: no TimeValue")
        elif tv.GetValue(0) != t:
            bad.append(f"{os.path.basename(f)}: TimeValue {tv.GetValue(0)!r} != {t!r}")
    # The file group opened without the .pvd (File > Open on result_*.vtu): ParaView
    # takes the times from TimeValue.
    group = simple.XMLUnstructuredGridReader(FileName=[f for _, f in entries])
    group.UpdatePipelineInformation()
    group_times = list(group.TimestepValues or [])
    simple.Delete(group)
    if group_times != [t for t, _ in entries]:
        bad.append(f"file group opened without the .pvd has times {group_times[:4]}..., "
                   f".pvd has {[t for t, _ in entries][:4]}...")
    if bad:
        report.line("FAIL", "time", name, f"{len(bad)} problems; first: {bad[0]}")
    else:
        report.line("PASS", "time", name, f"TimeValue = .pvd timestep in all {len(datasets)} files; "
                    "the file group alone has the same times")

    check_tensor(report, name, datasets)
    check_units(report, name, first)
    if any(d.GetFieldData().GetArray("frequency_hz") is not None for _, _, d in datasets) or "mode" in name:
        freqs = [d.GetFieldData().GetArray("frequency_hz") for _, _, d in datasets]
        bad = [os.path.basename(f) for (_, f, _), a in zip(datasets, freqs) if a is None or not a.GetValue(0) > 0]
        if bad:
            report.line("FAIL", "modes", name, f"no frequency_hz > 0 in {bad}")
        else:
            report.line("PASS", "modes", name, "frequencies " + ", ".join(f"{a.GetValue(0):.4g} Hz" for a in freqs))
    return datasets


def check_tensor(report, name, datasets):
    found = None
    for _, f, d in datasets:
        a = d.GetPointData().GetArray("stress")
        if a is not None:
            found = (f, a)
            break
    if found is None:
        report.line("SKIP", "tensor", name, "no stress array in this series")
        return
    f, a = found
    comps = [a.GetComponentName(i) for i in range(a.GetNumberOfComponents())]
    if a.GetNumberOfComponents() == 6 and comps == TENSOR:
        report.line("PASS", "tensor", name, f"stress components {comps}")
    else:
        report.line("FAIL", "tensor", name, f"{os.path.basename(f)}: stress has "
                    f"{a.GetNumberOfComponents()} components named {comps}, want {TENSOR}")


def check_units(report, name, d):
    missing, units = [], {}
    for attrs in (d.GetPointData(), d.GetCellData()):
        for n, a in arrays_of(attrs).items():
            info = a.GetInformation()
            if info.Has(vtkDataArray.UNITS_LABEL()):
                units[n] = info.Get(vtkDataArray.UNITS_LABEL())
            else:
                missing.append(n)
    if missing:
        report.line("FAIL", "units", name, f"no UNITS_LABEL on {missing} (have {units})")
    else:
        report.line("PASS", "units", name, f"{units}")


def probe_points(summary):
    """[(name, (x, y, z))] from summary.json probes.

    A location is a list [x, y, z] / [r, x], or an object {"x", "y", "z"} (sector) or
    {"r", "x"} (strip, grid coordinates (x, y, z) = (r, x, 0))."""
    out = []
    for p in summary.get("probes", []):
        loc = p["location"]
        if isinstance(loc, dict):
            if {"x", "y", "z"} <= set(loc):
                xyz = [loc["x"], loc["y"], loc["z"]]
            elif {"r", "x"} <= set(loc) and "theta" not in loc:
                xyz = [loc["r"], loc["x"], 0.0]
            else:
                raise ValueError(f"probe {p.get('name')!r}: unsupported location {loc}")
        else:
            xyz = list(loc) + [0.0] * (3 - len(loc))
        out.append((p["name"], tuple(float(v) for v in xyz[:3])))
    return out


def read_history(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def probe_value(probe, t, array):
    probe.UpdatePipeline(t)
    data = servermanager.Fetch(probe)
    a = data.GetPointData().GetArray(array)
    valid = data.GetPointData().GetArray("vtkValidPointMask")
    if a is None or (valid is not None and valid.GetTuple1(0) == 0):
        return None
    return a.GetValue(0)


def nudged(xyz, bounds):
    """xyz with each coordinate that lies on the grid's bounding box moved inward by 1e-7
    of the box's extent in that axis.

    ParaView 5.11's ProbeLocation finds no cell for a point exactly on the grid's upper
    boundary (the strip's mid-plane x = h: found at h - 1e-10 m, not at h - 3e-11 m),
    whatever its Tolerance. The probes that sit there are on symmetry or insulated faces,
    where the normal gradient is ~0, so the move changes the value by far less than the
    tolerance; the check names the nudged probes."""
    out = []
    for k, v in enumerate(xyz):
        lo, hi = bounds[2 * k], bounds[2 * k + 1]
        step = 1e-7 * (hi - lo)
        if math.isclose(v, hi, rel_tol=1e-12, abs_tol=1e-15):
            v = hi - step
        elif math.isclose(v, lo, rel_tol=1e-12, abs_tol=1e-15):
            v = lo + step
        out.append(v)
    return out


# ProbeLocation's own error bound: VTK's quadratic hexahedron stops its inverse map at a
# parametric step of 1e-3 (VTK_HEX_CONVERGED): measured 9.1e-4 K on the default sector.
PARAVIEW_PROBE_TOL = 2e-3


def exact_value(data, xyz, array):
    """`array` at xyz interpolated with VTK's own shape functions of the cell containing
    it (the node order and values as ParaView reads them), the inverse map solved by
    Newton to 1e-13 in parametric coordinates."""
    loc = vtkCellLocator()
    loc.SetDataSet(data)
    loc.BuildLocator()
    closest, cid, sub, dist2 = [0.0, 0.0, 0.0], reference(0), reference(0), reference(0.0)
    loc.FindClosestPoint(list(xyz), closest, cid, sub, dist2)
    if cid.get() < 0:
        return None
    cell = data.GetCell(cid.get())
    n, dim = cell.GetNumberOfPoints(), cell.GetCellDimension()
    pts = [cell.GetPoints().GetPoint(i) for i in range(n)]
    p = [0.0, 0.0, 0.0]
    cell.GetParametricCenter(p)
    w, d = [0.0] * n, [0.0] * (dim * n)
    for _ in range(60):
        cell.InterpolateFunctions(p, w)
        cell.InterpolateDerivs(p, d)
        x = [sum(w[k] * pts[k][i] for k in range(n)) for i in range(3)]
        r = [xyz[i] - x[i] for i in range(3)]
        jac = [[sum(d[j * n + k] * pts[k][i] for k in range(n)) for j in range(dim)] for i in range(3)]
        # least squares J dp = r (3 x dim) via the normal equations
        a = [[sum(jac[i][j] * jac[i][m] for i in range(3)) for m in range(dim)] for j in range(dim)]
        b = [sum(jac[i][j] * r[i] for i in range(3)) for j in range(dim)]
        dp = solve(a, b)
        for j in range(dim):
            p[j] += dp[j]
        if max(abs(v) for v in dp) < 1e-13:
            break
    cell.InterpolateFunctions(p, w)
    values = data.GetPointData().GetArray(array)
    ids = cell.GetPointIds()
    return sum(w[k] * values.GetValue(ids.GetId(k)) for k in range(n))


def solve(a, b):
    """Gaussian elimination for the small (<= 3x3) system a x = b."""
    m = len(b)
    a = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(m):
        piv = max(range(c, m), key=lambda r: abs(a[r][c]))
        a[c], a[piv] = a[piv], a[c]
        for r in range(c + 1, m):
            f = a[r][c] / a[c][c]
            a[r] = [x - f * y for x, y in zip(a[r], a[c])]
    x = [0.0] * m
    for r in reversed(range(m)):
        x[r] = (a[r][m] - sum(a[r][k] * x[k] for k in range(r + 1, m))) / a[r][r]
    return x


def history_row(rows, t):
    return next((r for r in rows if math.isclose(float(r[0]), t, rel_tol=1e-12, abs_tol=1e-12)), None)


def check_probes(report, result_dir, tol):
    """`probes`: VTK's shape functions on the grid ParaView read reproduce history.csv to
    `tol`; `paraview_probe`: ProbeLocation and PlotDataOverTime (what a user clicks) agree
    to PARAVIEW_PROBE_TOL."""
    where = os.path.basename(os.path.normpath(result_dir))
    pvd = os.path.join(result_dir, "result.pvd")
    hist = os.path.join(result_dir, "history.csv")
    summ = os.path.join(result_dir, "summary.json")
    if not all(os.path.isfile(p) for p in (pvd, hist, summ)):
        report.line("SKIP", "probes", where, "needs result.pvd, history.csv and summary.json")
        return
    with open(summ) as fh:
        probes = probe_points(json.load(fh))
    header, rows = read_history(hist)
    times = [t for t, _ in pvd_entries(pvd)]
    reader = simple.PVDReader(FileName=pvd)
    grids = {}
    for t in times:
        reader.UpdatePipeline(t)
        grids[t] = servermanager.Fetch(reader)
    bounds = grids[times[0]].GetBounds()
    exact = {"worst": 0.0, "fail": []}
    raw = {"worst": 0.0, "fail": [], "notes": []}
    for name, xyz in probes:
        if name not in header:
            exact["fail"].append(f"probe {name!r} not a history.csv column")
            continue
        col = header.index(name)
        for t in times:
            row = history_row(rows, t)
            if row is None or row[col] == "":
                exact["fail"].append(f"{name} t={t:g}: no history.csv value")
                continue
            got = exact_value(grids[t], xyz, "temperature")
            if got is None:
                exact["fail"].append(f"{name} at {xyz} t={t:g}: no cell / no temperature array")
                continue
            err = abs(got - float(row[col]))
            exact["worst"] = max(exact["worst"], err)
            if err > tol:
                exact["fail"].append(f"{name} t={t:g}: VTK interpolation {got!r} K, history.csv {row[col]} K")
        raw_probe(reader, name, xyz, col, times, rows, bounds, raw)
    for key, res, limit in (("probes", exact, tol), ("paraview_probe", raw, PARAVIEW_PROBE_TOL)):
        if res["fail"]:
            report.line("FAIL", key, where, f"{len(res['fail'])} problems; first: {res['fail'][0]}")
            for f in res["fail"][1:6]:
                print(f"     {'':14} {f}")
        else:
            notes = "".join(f"; {n}" for n in res.get("notes", []))
            report.line("PASS", key, where, f"{len(probes)} probes x {len(times)} times, max "
                        f"|ParaView - history.csv| = {res['worst']:.3g} K (limit {limit:g} K){notes}")


def raw_probe(reader, name, xyz, col, times, rows, bounds, res):
    """ProbeLocation at each time and PlotDataOverTime over all, against history.csv."""
    probe = simple.ProbeLocation(Input=reader, ProbeType="Fixed Radius Point Source")
    probe.ProbeType.Center = list(xyz)
    probe.ProbeType.NumberOfPoints = 1
    probe.ProbeType.Radius = 0.0
    if probe_value(probe, times[0], "temperature") is None:
        probe.ProbeType.Center = nudged(xyz, bounds)
        res["notes"].append(f"{name} on the grid boundary, probed at {list(probe.ProbeType.Center)}")
    for t in times:
        row = history_row(rows, t)
        if row is None or row[col] == "":
            continue
        got = probe_value(probe, t, "temperature")
        if got is None:
            res["fail"].append(f"{name} at {xyz} t={t:g}: ProbeLocation finds no temperature")
            continue
        res["worst"] = max(res["worst"], abs(got - float(row[col])))
        if abs(got - float(row[col])) > PARAVIEW_PROBE_TOL:
            res["fail"].append(f"{name} t={t:g}: ProbeLocation {got!r} K, history.csv {row[col]} K")
    problem = check_plot_over_time(probe, times, rows, col, PARAVIEW_PROBE_TOL)
    if problem:
        res["fail"].append(f"{name}: PlotDataOverTime: {problem}")
    simple.Delete(probe)


def check_plot_over_time(probe, times, rows, col, tol):
    """The user's route: Plot Data Over Time on the probe; returns a problem or None."""
    plot = simple.PlotDataOverTime(Input=probe)
    plot.OnlyReportSelectionStatistics = 0
    plot.UpdatePipeline()
    out = servermanager.Fetch(plot)
    table = out.GetBlock(0) if out.IsA("vtkMultiBlockDataSet") else out
    simple.Delete(plot)
    if table is None:
        return "no output table"
    tcol, temp = table.GetColumnByName("Time"), table.GetColumnByName("temperature")
    if tcol is None or temp is None:
        return "no Time/temperature columns"
    for i in range(table.GetNumberOfRows()):
        t = tcol.GetValue(i)
        row = next((r for r in rows if math.isclose(float(r[0]), t, rel_tol=1e-12, abs_tol=1e-12)), None)
        if row is None or row[col] == "":
            continue
        if abs(temp.GetValue(i) - float(row[col])) > tol:
            return f"t={t:g}: {temp.GetValue(i)!r} K vs history.csv {row[col]} K"
    if table.GetNumberOfRows() != len(times):
        return f"{table.GetNumberOfRows()} rows for {len(times)} times"
    return None


def check_stress_history(report, result_dir):
    where = os.path.basename(os.path.normpath(result_dir))
    path = os.path.join(result_dir, "stress_history.csv")
    hist = os.path.join(result_dir, "history.csv")
    if os.path.isfile(hist):
        header, rows = read_history(hist)
        empty = [(r[0], header[k]) for r in rows for k, v in enumerate(r) if v == ""]
        if empty:
            report.line("FAIL", "history", where, f"history.csv has {len(empty)} empty cells "
                        f"(ParaView reads them as 0), first at t={empty[0][0]} column {empty[0][1]!r}")
        else:
            report.line("PASS", "history", where, f"history.csv: {len(rows)} rows, no empty cells")
    if not os.path.isfile(path):
        report.line("SKIP", "stress_history", where, "no stress_history.csv")
        return
    header, rows = read_history(path)
    empty = sum(1 for r in rows for v in r if v == "")
    if empty:
        report.line("FAIL", "stress_history", where, f"{empty} empty cells")
    else:
        report.line("PASS", "stress_history", where, f"{len(rows)} rows, columns {header}")


def main(argv):
    tol = 1e-6
    dirs = []
    args = iter(argv[1:])
    for a in args:
        if a == "--tol":
            tol = float(next(args))
        else:
            dirs.append(a)
    if not dirs:
        print(__doc__, file=sys.stderr)
        return 2
    report = Report()
    for d in dirs:
        if not os.path.isdir(d):
            report.line("FAIL", "dir", d, "not a directory")
            continue
        pvds = sorted(f for f in os.listdir(d) if f.endswith(".pvd"))
        if not pvds:
            report.line("FAIL", "arrays", d, "no .pvd file")
        for p in pvds:
            check_series(report, os.path.join(d, p))
        check_probes(report, d, tol)
        check_stress_history(report, d)
    print(f"{'FAILED' if report.failed else 'OK'}: {report.failed} failing checks", flush=True)
    return 1 if report.failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
