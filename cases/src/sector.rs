//! `model = "sector3d"`: the 1/6 sector of the vented (drilled) disc (SPEC §4), meshed by
//! brakefe (spade triangulation → quads → Hex20 extrusion), with the same load models as
//! the strip, and a 2D-vs-3D comparison against the planar and axisymmetric strips of
//! the same section (seed Table 6.10).

use crate::load::SpaceShape;
use crate::parse::{check_range, parse_case};
use crate::schema::{self, ConvectionSpec, Disc, LoadSpec, Pad, ProbeSpec, SeedCheck, TimeSpec};
use crate::strip::StripMesh;
use crate::thermal::{CaseInputs, Meshed, ThermalResult, ThermalSetup};
use crate::{CaseContext, CaseError};
use mesh::sector::{Hole, SectorSpec};
use serde::Deserialize;
use serde_json::{json, Value};
use solver::mapping::Geometry;

/// A sector case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectorCase {
    pub name: String,
    pub model: String,
    #[serde(default = "d_t0")]
    pub initial_temperature: f64,
    pub disc: Disc,
    pub pad: Pad,
    pub load: LoadSpec,
    #[serde(default)]
    pub convection: ConvectionSpec,
    #[serde(default)]
    pub time: TimeSpec,
    #[serde(default)]
    pub sector: SectorGeometry,
    #[serde(default)]
    pub mesh: SectorMesh,
    #[serde(default)]
    pub probe: Vec<ProbeSpec>,
    #[serde(default)]
    pub seed_check: SeedCheck,
    #[serde(default)]
    pub compare: Compare,
    pub stress: Option<toml::Value>,
    #[serde(default)]
    pub solver: schema::SolverSpec,
}
fn d_t0() -> f64 {
    300.0
}

/// `[sector]`: the angle and the holes.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectorGeometry {
    /// degrees, (0, 360], default 60
    #[serde(default = "d_angle")]
    pub angle_deg: f64,
    /// default: four Ø 6 mm holes at (60 mm, 12°), (75, 24°), (90, 36°), (105, 48°) (assumed, SPEC §4)
    #[serde(default = "d_holes")]
    pub holes: Vec<HoleSpec>,
}
fn d_angle() -> f64 {
    60.0
}
fn d_holes() -> Vec<HoleSpec> {
    [(0.060, 12.0), (0.075, 24.0), (0.090, 36.0), (0.105, 48.0)]
        .into_iter()
        .map(|(r, theta_deg)| HoleSpec {
            r,
            theta_deg,
            diameter: 0.006,
        })
        .collect()
}
impl Default for SectorGeometry {
    fn default() -> Self {
        SectorGeometry {
            angle_deg: d_angle(),
            holes: d_holes(),
        }
    }
}

/// A hole: centre radius (m), angle (degrees), diameter (m).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoleSpec {
    pub r: f64,
    pub theta_deg: f64,
    pub diameter: f64,
}

/// `[mesh]` of a sector.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectorMesh {
    /// target element size away from holes, m (default 0.004)
    #[serde(default = "d_size")]
    pub size: f64,
    /// size at hole walls / size, (0, 1] (default 0.25)
    #[serde(default = "d_ratio")]
    pub hole_size_ratio: f64,
    /// largest chord sagitta on arcs, m (default 2e-5)
    #[serde(default = "d_chord")]
    pub chord_tolerance: f64,
    /// brick layers through the half thickness (default 2; the seed used 1)
    #[serde(default = "d_layers")]
    pub layers: usize,
    /// element budget (default 200 000)
    #[serde(default = "d_budget")]
    pub max_elements: usize,
    #[serde(default = "d_points")]
    pub cell_points: usize,
    #[serde(default = "d_points")]
    pub face_points: usize,
}
fn d_size() -> f64 {
    0.004
}
fn d_ratio() -> f64 {
    0.25
}
fn d_chord() -> f64 {
    2e-5
}
fn d_layers() -> usize {
    2
}
fn d_budget() -> usize {
    200_000
}
fn d_points() -> usize {
    3
}
impl Default for SectorMesh {
    fn default() -> Self {
        SectorMesh {
            size: d_size(),
            hole_size_ratio: d_ratio(),
            chord_tolerance: d_chord(),
            layers: d_layers(),
            max_elements: d_budget(),
            cell_points: 3,
            face_points: 3,
        }
    }
}

/// `[compare]`: the 2D strips solved beside the sector for the 2D-vs-3D table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Compare {
    /// default true
    #[serde(default = "d_true")]
    pub strip: bool,
    /// radial elements of the comparison strips (default 57)
    #[serde(default = "d_radial")]
    pub radial_elements: usize,
}
fn d_true() -> bool {
    true
}
fn d_radial() -> usize {
    57
}
impl Default for Compare {
    fn default() -> Self {
        Compare {
            strip: true,
            radial_elements: d_radial(),
        }
    }
}

impl SectorCase {
    fn inputs(&self) -> CaseInputs<'_> {
        CaseInputs {
            name: &self.name,
            disc: &self.disc,
            convection: &self.convection,
            time: &self.time,
            probes: &self.probe,
            seed_check: &self.seed_check,
            initial_temperature: self.initial_temperature,
            stress: self.stress.as_ref(),
            solver: &self.solver,
        }
    }
    /// The inputs of the 2D comparison strips: the case's own, thermal only, with the
    /// strip's default probes (r_e at x = 0, h/2, h).
    fn strip_inputs(&self) -> CaseInputs<'_> {
        CaseInputs {
            probes: &[],
            stress: None,
            ..self.inputs()
        }
    }
}

/// Parse, validate and mesh a sector case.
pub fn setup(ctx: &CaseContext, text: &str) -> Result<(ThermalSetup, SectorCase), CaseError> {
    let c: SectorCase = parse_case(ctx, text)?;
    let r = schema::resolve_common(
        ctx,
        &c.disc,
        &c.pad,
        &c.load,
        &c.time,
        &c.convection,
        c.initial_temperature,
    )?;
    check_range(
        ctx,
        "sector.angle_deg",
        c.sector.angle_deg,
        1e-6,
        360.0,
        "°",
    )?;
    crate::strip::check_points(ctx, "mesh.cell_points", c.mesh.cell_points)?;
    crate::strip::check_points(ctx, "mesh.face_points", c.mesh.face_points)?;
    let spec = SectorSpec {
        r_inner: c.disc.inner_radius,
        r_outer: c.disc.outer_radius,
        half_thickness: c.disc.half_thickness,
        angle_deg: c.sector.angle_deg,
        holes: c
            .sector
            .holes
            .iter()
            .map(|h| Hole {
                r: h.r,
                theta_deg: h.theta_deg,
                diameter: h.diameter,
            })
            .collect(),
        pad_band: (r.band.r1, r.band.r2),
        size: c.mesh.size,
        hole_size_ratio: c.mesh.hole_size_ratio,
        chord_tolerance: c.mesh.chord_tolerance,
        layers: c.mesh.layers,
        max_elements: c.mesh.max_elements,
    };
    let (mesh, report) = mesh::sector::sector(&spec).map_err(|e| crate::mesh_error(ctx, e))?;
    let sets = schema::convection_sets(
        ctx,
        &c.convection,
        &mesh,
        &["friction_face_free", "inner_rim", "outer_rim", "hole_walls"],
    )?;
    let half_angle = 0.5 * c.sector.angle_deg;
    let at = |r: f64, x: f64, theta_deg: f64| {
        let t = theta_deg.to_radians();
        [r * t.cos(), r * t.sin(), x]
    };
    let h = c.disc.half_thickness;
    let re = r.band.effective_radius;
    let (probes, surface_probe) =
        crate::thermal::place_probes(ctx, &mesh, &c.probe, re, h, |r, x, theta| {
            at(r, x, theta.unwrap_or(half_angle))
        })?;
    let mesh_seconds = report.mesh_seconds;
    let flux_exact = band_flux_integral(
        &r.load.space,
        r.band.r1,
        r.band.r2,
        c.sector.angle_deg,
        &spec.holes,
    );
    let meshed = Meshed {
        model: "sector3d",
        geometry: Geometry::Solid,
        geometry_name: "solid".into(),
        convection_sets: sets,
        probes,
        surface_probe,
        cell_points: c.mesh.cell_points,
        face_points: c.mesh.face_points,
        mesh_info: json!({ "spec": spec, "report": report }),
        mesh_seconds,
        location: |x| json!({ "x": x[0], "y": x[1], "z": x[2], "r": x[0].hypot(x[1]), "theta_deg": x[1].atan2(x[0]).to_degrees() }),
        radius_of: |x| x[0].hypot(x[1]),
        flux_integral_exact: flux_exact,
        mesh,
    };
    let setup = ThermalSetup::new(ctx, &c.inputs(), r, meshed)?;
    Ok((setup, c))
}

/// ∫ q̂ dA over the pad band of the sector minus the hole openings, exact: the band
/// sector's integral less, for each hole, the area of the hole disc inside the annulus
/// [r1, r2] (two circle–circle lens areas). Holes lie inside the sector (the mesher keeps
/// them clear of the cuts). For the radial (pressure) flux the holes have no short closed
/// form: None when a hole meets the band.
fn band_flux_integral(
    space: &SpaceShape,
    r1: f64,
    r2: f64,
    angle_deg: f64,
    holes: &[Hole],
) -> Option<f64> {
    let band = space.band_integral(r1, r2, angle_deg.to_radians());
    let cut: f64 = holes
        .iter()
        .map(|h| lens(r2, h.r, 0.5 * h.diameter) - lens(r1, h.r, 0.5 * h.diameter))
        .sum();
    match space {
        SpaceShape::Uniform { q0 } => Some(band - q0 * cut),
        SpaceShape::Radial { .. } if cut == 0.0 => Some(band),
        SpaceShape::Radial { .. } => None,
    }
}

/// Area of the intersection of the disc of radius `big` about the origin with the disc of
/// radius `a` about a point at distance `d` (the classic two-circle lens).
fn lens(big: f64, d: f64, a: f64) -> f64 {
    if d >= big + a {
        return 0.0;
    }
    if d <= (big - a).abs() {
        return std::f64::consts::PI * big.min(a).powi(2);
    }
    let alpha = ((d * d + big * big - a * a) / (2.0 * d * big))
        .clamp(-1.0, 1.0)
        .acos();
    let beta = ((d * d + a * a - big * big) / (2.0 * d * a))
        .clamp(-1.0, 1.0)
        .acos();
    let k = (-d + big + a) * (d + big - a) * (d - big + a) * (d + big + a);
    big * big * alpha + a * a * beta - 0.5 * k.max(0.0).sqrt()
}

/// The comparison row of one model: peak temperature, surface temperature at the probe
/// radius at the stop time, average surface rise over the stop.
fn compare_row(setup: &ThermalSetup, r: &ThermalResult) -> Value {
    let stop = setup.load.summary.stop_time;
    // the history row closest to the stop time (the grid hits it when end = "stop")
    let row = r
        .history
        .iter()
        .min_by(|a, b| (a[0] - stop).abs().total_cmp(&(b[0] - stop).abs()))
        .expect("history has the initial row");
    let surface_at_stop = setup
        .probes
        .iter()
        .position(|p| p.name == "surface")
        .map(|i| row[i + 1]);
    json!({
        "peak_temperature": r.max_value,
        "peak_time": r.max_time,
        "surface_temperature_at_stop": surface_at_stop,
        "avg_surface_rise": r.surface_avg_rise,
    })
}

fn pct(a: Option<f64>, b: Option<f64>) -> Value {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 => json!(100.0 * (a - b) / b),
        _ => Value::Null,
    }
}

/// Run a sector case (and its 2D comparison strips) and write the outputs.
pub fn run(ctx: &CaseContext, text: &str) -> Result<crate::CaseOutcome, CaseError> {
    let total = std::time::Instant::now();
    let (setup, case) = setup(ctx, text)?;
    let mut plan = crate::coupled::prepare(ctx, &setup)?;
    let mut result = crate::thermal::run_thermal(ctx, &setup)?;
    let stress = match plan.as_mut() {
        Some(p) => Some(crate::coupled::stress_pass(ctx, &setup, &mut result, p)?),
        None => None,
    };
    let mut summary = result.summary.clone();
    if let Some(st) = &stress {
        summary["stress"] = st.summary.clone();
    }
    if case.compare.strip {
        let mut table = serde_json::Map::new();
        let three = compare_row(&setup, &result);
        table.insert("sector3d".into(), three.clone());
        let mesh2d = StripMesh {
            radial_elements: Some(case.compare.radial_elements),
            axial_elements: Some(case.mesh.layers),
            cell_points: case.mesh.cell_points,
            face_points: case.mesh.face_points,
            ..StripMesh::default()
        };
        for (geometry, gname) in [
            (Geometry::Planar { thickness: 1.0 }, "planar"),
            (Geometry::Axisymmetric, "axisymmetric"),
        ] {
            let r = schema::resolve_common(
                ctx,
                &case.disc,
                &case.pad,
                &case.load,
                &case.time,
                &case.convection,
                case.initial_temperature,
            )?;
            let s2 = crate::strip::build(ctx, &case.strip_inputs(), r, geometry, gname, &mesh2d)?;
            let r2 = crate::thermal::run_thermal(ctx, &s2)?;
            let two = compare_row(&s2, &r2);
            let mut diff = serde_json::Map::new();
            for k in [
                "peak_temperature",
                "surface_temperature_at_stop",
                "avg_surface_rise",
            ] {
                diff.insert(format!("{k}_pct"), pct(three[k].as_f64(), two[k].as_f64()));
            }
            let mut row = two.as_object().cloned().unwrap_or_default();
            row.insert("sector_minus_strip".into(), Value::Object(diff));
            table.insert(format!("strip2d_{gname}"), Value::Object(row));
        }
        summary["comparison_2d_3d"] = Value::Object(table);
    }
    summary["timing"]["total"] = json!(total.elapsed().as_secs_f64());
    crate::write::write_thermal(ctx, &setup, &result, stress.as_ref(), &summary)?;
    let mut o = crate::thermal::outcome(ctx, &setup, &result);
    if let Some(st) = &stress {
        o.metrics.extend(st.metrics.iter().cloned());
    }
    if let Some(t) = summary.get("comparison_2d_3d") {
        for g in ["planar", "axisymmetric"] {
            if let Some(v) =
                t[format!("strip2d_{g}")]["sector_minus_strip"]["peak_temperature_pct"].as_f64()
            {
                o.metrics.push((format!("peak_vs_{g}_pct"), v));
            }
        }
    }
    Ok(o)
}

/// Mesh only (for `brakefe mesh`).
pub fn mesh_only(ctx: &CaseContext, text: &str) -> Result<std::path::PathBuf, CaseError> {
    let (setup, _) = setup(ctx, text)?;
    crate::write::write_mesh_only(ctx, &setup.mesh, &setup.name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Lens areas: disjoint, contained, and the symmetric half-overlap of two unit circles
    /// at distance 1 (2π/3 − √3/2).
    #[test]
    fn lens_area() {
        assert_eq!(lens(1.0, 3.0, 1.0), 0.0);
        assert!((lens(5.0, 1.0, 1.0) - PI).abs() < 1e-15);
        assert!((lens(1.0, 1.0, 1.0) - (2.0 * PI / 3.0 - 3f64.sqrt() / 2.0)).abs() < 1e-14);
        // a hole straddling a band edge, against a midpoint-grid quadrature of the
        // indicator of (inside the hole) ∧ (inside r = 60 mm)
        let (big, d, a) = (0.060, 0.0605, 0.003);
        let n = 2000;
        let h = 2.0 * a / n as f64;
        let mut area = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (x, y) = (d - a + (i as f64 + 0.5) * h, -a + (j as f64 + 0.5) * h);
                if (x - d).powi(2) + y * y <= a * a && x * x + y * y <= big * big {
                    area += h * h;
                }
            }
        }
        let exact = lens(big, d, a);
        assert!((exact - area).abs() / exact < 1e-3, "{exact} vs {area}");
    }
}
