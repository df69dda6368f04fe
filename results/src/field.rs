//! Values read from a case's stored field files (`result_NNNN.vtu`, `stress_NNNN.vtu`).
//!
//! Coordinates: strip points are (r, x, 0), x the depth below the friction face; sector
//! points are (x, y, z) with z the depth and θ = atan2(y, x). A temperature at a point that
//! is not a probe is taken at the **nearest stored node** of the **nearest stored time**
//! (the field files are written every `time.output_every` steps): no interpolation in
//! space or time, and the note of the comparison row says which file, time and node were
//! used. Probes are interpolated by the solver at every step and should be preferred.

use output::{read_vtu_fields, PvdEntry, VtuFields};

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

fn nearest_node(points: &[[f64; 3]], p: [f64; 3]) -> Option<(usize, f64)> {
    points
        .iter()
        .enumerate()
        .map(|(k, q)| {
            (
                k,
                ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)).sqrt(),
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Temperature (K) at (r, depth, θ) and time t from the nearest stored node and file.
pub fn temperature_at(
    case: &CaseResult,
    r: f64,
    depth: f64,
    theta_deg: Option<f64>,
    t: f64,
) -> Result<(f64, String), String> {
    let entries = case.series("result").map_err(|e| e.to_string())?;
    let entry = nearest_entry(&entries, t)
        .ok_or_else(|| format!("case {:?} has no result.pvd field series", case.name))?;
    let fields = read_vtu_fields(&entry.file, &["temperature"]).map_err(|e| e.to_string())?;
    let p = target(case, r, depth, theta_deg);
    let (k, dist) = nearest_node(&fields.points, p).ok_or("empty field file")?;
    let limit = 0.01 * case.number("pad_band.outer_radius").unwrap_or(0.1);
    if dist > limit {
        return Err(format!(
            "({r} m, {depth} m) is {:.2} mm from the nearest node: outside the disc",
            dist * 1e3
        ));
    }
    let q = fields.points[k];
    let value = fields.array("temperature").map_or(f64::NAN, |a| a[k]);
    let file = entry
        .file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok((
        value,
        format!(
            "not a probe: nearest stored field {file} (t = {:.6} s) and nearest node ({:.6}, {:.6}, {:.6}) m, {:.3} mm away",
            entry.time,
            q[0],
            q[1],
            q[2],
            dist * 1e3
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
