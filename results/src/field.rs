//! Values read from a case's stored field files (`result_NNNN.vtu`, `stress_NNNN.vtu`).
//!
//! Coordinates: strip points are (r, x, 0), x the depth below the friction face; sector
//! points are (x, y, z) with z the depth and θ = atan2(y, x). A temperature at a point that
//! is not a probe is the FE field there: the cell containing the point is found and
//! `T(ξ) = Σ_i N_i(ξ) T_i` evaluated with its shape functions (the cells are read from the
//! field file). In time the stored files (written every `time.output_every` steps) are
//! interpolated linearly, so between them the value is an approximation of the solution
//! that was computed; the note of the comparison row names the files, times and cell.
//! Probes are interpolated by the solver at every step and should be preferred.

use std::path::Path;

use mesh::locate::{interpolation_weights, PointLocator};
use mesh::{CellKind, Mesh};
use output::{read_vtu_fields, read_vtu_fields_and_cells, PvdEntry, VtuCells, VtuFields};

use crate::case::CaseResult;

/// The point (x, y, z) of the file for (r, depth, θ) of `case` (θ default: the first
/// probe's θ, i.e. half the sector angle for the default probes).
fn target(case: &CaseResult, r: f64, depth: f64, theta_deg: Option<f64>) -> [f64; 3] {
    if case.model() == "sector3d" {
        let th = theta_deg
            .or_else(|| {
                case.value("probes")
                    .and_then(|p| p.get(0))
                    .and_then(|p| p.get("location")?.get("theta_deg")?.as_f64())
            })
            .unwrap_or(30.0)
            .to_radians();
        [r * th.cos(), r * th.sin(), depth]
    } else {
        [r, depth, 0.0]
    }
}

fn nearest_entry(entries: &[PvdEntry], t: f64) -> Option<&PvdEntry> {
    entries
        .iter()
        .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs()))
}

/// The stored times around `t`: `(first, second, weight of second)`; one entry (weight 0)
/// when t is a stored time or outside the stored range (then the nearest end).
fn bracket(entries: &[PvdEntry], t: f64) -> Option<(&PvdEntry, &PvdEntry, f64)> {
    let mut sorted: Vec<&PvdEntry> = entries.iter().collect();
    sorted.sort_by(|a, b| a.time.total_cmp(&b.time));
    let (first, last) = (*sorted.first()?, *sorted.last()?);
    if t <= first.time {
        return Some((first, first, 0.0));
    }
    if t >= last.time {
        return Some((last, last, 0.0));
    }
    let k = sorted.partition_point(|e| e.time <= t);
    let (a, b) = (sorted[k - 1], sorted[k]);
    let w = (t - a.time) / (b.time - a.time);
    let tol = 1e-12 * b.time.abs().max(1.0);
    if (t - a.time).abs() <= tol {
        Some((a, a, 0.0))
    } else {
        Some((a, b, w))
    }
}

/// The cell kind of a VTK cell type id, when it is one brakefe meshes use.
fn kind_of(vtk: u8) -> Option<CellKind> {
    match vtk {
        23 => Some(CellKind::Quad8),
        25 => Some(CellKind::Hex20),
        22 => Some(CellKind::Tri6),
        24 => Some(CellKind::Tet10),
        _ => None,
    }
}

/// The mesh of a field file (one cell kind; VTK node order is the mesh's own order).
fn mesh_of(file: &Path, points: &[[f64; 3]], cells: VtuCells) -> Result<Mesh, String> {
    let name = file.display();
    let first = *cells.types.first().ok_or(format!("{name}: no cells"))?;
    let kind = kind_of(first).ok_or(format!(
        "{name}: VTK cell type {first} is not Quad8, Hex20, Tri6 or Tet10"
    ))?;
    if cells.types.iter().any(|&t| t != first) {
        return Err(format!(
            "{name}: mixed cell types (one kind per result file expected)"
        ));
    }
    let n = kind.nodes();
    let regular = cells
        .offsets
        .iter()
        .enumerate()
        .all(|(e, &o)| o == (e + 1) * n);
    if !regular {
        return Err(format!("{name}: a cell without {n} nodes"));
    }
    Ok(Mesh {
        kind,
        coords: points.to_vec(),
        cells: cells.connectivity,
        node_sets: Default::default(),
        face_sets: Default::default(),
    })
}

/// Temperature (K) at (r, depth, θ) and time t: the FE field of the stored file(s) at
/// that point, `T = Σ_i N_i(ξ) T_i` in the cell that contains it (shape functions of the
/// element, ξ by inverse mapping), linear in time between the two stored files around t.
pub fn temperature_at(
    case: &CaseResult,
    r: f64,
    depth: f64,
    theta_deg: Option<f64>,
    t: f64,
) -> Result<(f64, String), String> {
    let entries = case.series("result").map_err(|e| e.to_string())?;
    let (a, b, w) = bracket(&entries, t)
        .ok_or_else(|| format!("case {:?} has no result.pvd field series", case.name))?;
    let (fa, cells) =
        read_vtu_fields_and_cells(&a.file, &["temperature"]).map_err(|e| e.to_string())?;
    let mesh = mesh_of(&a.file, &fa.points, cells)?;
    let p = target(case, r, depth, theta_deg);
    let (cell, xi) = PointLocator::new(&mesh).locate(p).ok_or_else(|| {
        format!(
            "({r} m, {depth} m{}) is outside the mesh of {}",
            theta_deg.map_or(String::new(), |th| format!(", {th}°")),
            a.file.display()
        )
    })?;
    let weights = interpolation_weights(&mesh, cell, xi);
    let at = |f: &VtuFields, file: &Path| -> Result<f64, String> {
        let t = f
            .array("temperature")
            .ok_or_else(|| format!("{}: no temperature", file.display()))?;
        if t.len() != mesh.num_nodes() {
            return Err(format!(
                "{}: {} temperatures for {} nodes of {}",
                file.display(),
                t.len(),
                mesh.num_nodes(),
                a.file.display()
            ));
        }
        Ok(weights.iter().map(|&(i, n)| n * t[i]).sum())
    };
    let va = at(&fa, &a.file)?;
    let file_name = |e: &PvdEntry| {
        e.file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let place = format!(
        "interpolated in cell {cell} at ξ = ({:.4}, {:.4}, {:.4})",
        xi[0], xi[1], xi[2]
    );
    if w == 0.0 {
        let clamp = if (a.time - t).abs() > 1e-12 * t.abs().max(1.0) {
            format!(" (the stored time nearest to t = {t} s)")
        } else {
            String::new()
        };
        return Ok((
            va,
            format!(
                "not a probe: field {} at t = {:.6} s{clamp}, {place}",
                file_name(a),
                a.time
            ),
        ));
    }
    let fb = read_vtu_fields(&b.file, &["temperature"]).map_err(|e| e.to_string())?;
    let vb = at(&fb, &b.file)?;
    Ok((
        (1.0 - w) * va + w * vb,
        format!(
            "not a probe: fields {} (t = {:.6} s) and {} (t = {:.6} s), linear in time, {place}",
            file_name(a),
            a.time,
            file_name(b),
            b.time
        ),
    ))
}

/// The hoop stress of largest magnitude (Pa, signed) over every file of `stress.pvd`.
pub fn peak_hoop(case: &CaseResult) -> Result<(f64, String), String> {
    let entries = case.series("stress").map_err(|e| e.to_string())?;
    if entries.is_empty() {
        return Err(format!(
            "case {:?} has no stress results (no stress.pvd)",
            case.name
        ));
    }
    if case.model() == "strip2d" && case.text("geometry") == "planar" {
        return Err(format!(
            "case {:?} is a planar strip: it has no hoop stress (stress_zz is its out-of-plane stress)",
            case.name
        ));
    }
    let mut best = (0.0f64, 0.0f64);
    for e in &entries {
        let f = read_vtu_fields(&e.file, &["stress_hoop"]).map_err(|e| e.to_string())?;
        for &v in f.array("stress_hoop").unwrap_or(&[]) {
            if v.abs() > best.0.abs() {
                best = (v, e.time);
            }
        }
    }
    Ok((
        best.0,
        format!(
            "largest |stress_hoop| of {} stress files, at t = {:.6} s",
            entries.len(),
            best.1
        ),
    ))
}

/// The stored field file nearest in time to `t` and its `temperature`.
pub fn field_near(
    case: &CaseResult,
    t: f64,
    stem: &str,
) -> Result<Option<(f64, VtuFields)>, String> {
    let entries = case.series(stem).map_err(|e| e.to_string())?;
    let Some(entry) = nearest_entry(&entries, t) else {
        return Ok(None);
    };
    let f = read_vtu_fields(&entry.file, &["temperature"]).map_err(|e| e.to_string())?;
    Ok(Some((entry.time, f)))
}

/// Temperature through the thickness at (r_e, θ): the nodes of the through-thickness line
/// nearest to that point, as `(depth m, T K)` sorted by depth.
pub fn thickness_profile(case: &CaseResult, f: &VtuFields, r: f64) -> Vec<(f64, f64)> {
    let p = target(case, r, 0.0, None);
    type InPlane = fn(&[f64; 3]) -> [f64; 2];
    let (inplane, depth): (InPlane, usize) = if case.model() == "sector3d" {
        (|q| [q[0], q[1]], 2)
    } else {
        (|q| [q[0], 0.0], 1)
    };
    let t = f.array("temperature").unwrap_or(&[]);
    let target2 = inplane(&p);
    let d2 = |a: [f64; 2]| (a[0] - target2[0]).powi(2) + (a[1] - target2[1]).powi(2);
    // Columns of nodes (same in-plane position); of the four nearest, the one with the
    // most nodes through the thickness (a corner column of the quadratic elements, not a
    // mid-side one with only the corner depths).
    let key = |a: [f64; 2]| [(a[0] * 1e9).round() as i64, (a[1] * 1e9).round() as i64];
    let mut columns: std::collections::BTreeMap<[i64; 2], (f64, Vec<usize>)> = Default::default();
    for (k, q) in f.points.iter().enumerate() {
        let a = inplane(q);
        columns
            .entry(key(a))
            .or_insert_with(|| (d2(a), Vec::new()))
            .1
            .push(k);
    }
    let mut near: Vec<&(f64, Vec<usize>)> = columns.values().collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0));
    near.truncate(4);
    let Some(best) = near
        .iter()
        .max_by(|a, b| a.1.len().cmp(&b.1.len()).then(b.0.total_cmp(&a.0)))
    else {
        return Vec::new();
    };
    let mut out: Vec<(f64, f64)> = best
        .1
        .iter()
        .map(|&k| (f.points[k][depth], t.get(k).copied().unwrap_or(f64::NAN)))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.dedup_by(|a, b| a.0 == b.0);
    out
}

/// Temperature along the radius on the friction face (depth 0): strip: every face node;
/// sector: face nodes within `band` (m) of the ray θ. `(r m, T K)` sorted by r.
pub fn radial_profile(case: &CaseResult, f: &VtuFields, band: f64) -> Vec<(f64, f64)> {
    let t = f.array("temperature").unwrap_or(&[]);
    let sector = case.model() == "sector3d";
    let dir = target(case, 1.0, 0.0, None);
    let mut out: Vec<(f64, f64)> = f
        .points
        .iter()
        .zip(t)
        .filter_map(|(q, &v)| {
            if sector {
                let along = q[0] * dir[0] + q[1] * dir[1];
                let across = (q[1] * dir[0] - q[0] * dir[1]).abs();
                (q[2].abs() < 1e-12 && across <= band && along > 0.0).then(|| (q[0].hypot(q[1]), v))
            } else {
                (q[1].abs() < 1e-12).then_some((q[0], v))
            }
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}
