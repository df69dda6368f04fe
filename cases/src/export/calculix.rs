//! The thermal model of a case as a CalculiX (ccx) input deck.
//!
//! ```text
//!     C dT/dt + K T = f(t)     the same semi-discrete system brakefe assembles:
//!     *CONDUCTIVITY k, *SPECIFIC HEAT c, *DENSITY ρ       → C, conduction part of K
//!     *FILM  face, F<k>, T∞, h                             → ∫_Γc h NᵀN dΓ, ∫_Γc h T∞ N dΓ
//!     *DFLUX face, S<k>, q_f  with *AMPLITUDE g(t)          → ∫_pad q̂ g(t) N dΓ
//! ```
//!
//! Elements (node order identical to brakefe's, so ids are indices + 1 and no
//! permutation is applied; the coordinate-by-coordinate check is in the tests):
//! - strip, planar: `CPS8` with `*SOLID SECTION` thickness 1 m (brakefe's unit depth).
//!   CalculiX has no `DC2D8`; in a `*HEAT TRANSFER` step its plane elements carry only
//!   temperature. It expands them to C3D20 bricks whose out-of-plane nodes follow the
//!   plane's, so the field is brakefe's Quad8 field.
//! - strip, axisymmetric: `CAX8` (no `DCAX8` either), r = x₁, axis x₂, as brakefe's strip;
//!   CalculiX expands it over a small wedge: fluxes per unit area are unaffected, and the
//!   temperatures are those of the body of revolution.
//! - sector: `DC3D20` (CalculiX: identical to C3D20, 3×3×3 Gauss points).
//!
//! Faces: local face k of [`mesh::shape::cell_faces`] is label S(k+1) / F(k+1), which is
//! CalculiX's face numbering for all three (quadrilateral: 1-2, 2-3, 3-4, 4-1; brick: 1-2-3-4,
//! 5-8-7-6, 1-5-6-2, 2-6-7-3, 3-7-8-4, 4-8-5-1).
//!
//! Flux: uniform q̂ = q₀ is written on every pad-band face at its exact value. The pressure
//! model's q̂ = s·r varies over a face; `*DFLUX` takes one value per face (a varying one
//! needs a user subroutine), so each face gets its mean q_f = ∫ q̂ g dΓ / ∫ g dΓ (g the
//! geometry factor), by brakefe's face quadrature: the heat of every face is exact, its
//! split over the face's nodes differs from brakefe's at second order in the face size.
//!
//! Time: one `*HEAT TRANSFER, DIRECT` step with brakefe's fixed Δt; ccx integrates with
//! backward Euler (brakefe's `scheme = "theta"`, θ = 1; other schemes differ at O(Δt)).
//! The amplitude is g(t) at its breakpoints (exact for the piecewise-linear shapes); a
//! step of a flux table (two rows at one time) becomes a ramp over 10⁻⁹ of the end
//! time, starting at the step's time, so every increment end sees brakefe's left-
//! continuous value.

use crate::thermal::load::{SpaceShape, TimeShape};
use crate::thermal::model::{Model, ThermalSetup};
use crate::thermal::schema::StripGeometry;
use crate::{CaseContext, CaseError};
use mesh::import::write::{face_owners, to_inp_as, InpOptions};
use mesh::mapping::{map_face, Geometry, Mapped, ShapeTable};
use mesh::quadrature::Rule;
use mesh::shape::face_shape;
use solver::transient::Scheme;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The all-node set, all-element set, material and amplitude names of the deck.
pub const ALL_NODES: &str = "NALL";
pub const ALL_ELEMENTS: &str = "EALL";
pub const MATERIAL: &str = "DISC";
pub const AMPLITUDE: &str = "BRAKING";

/// A written deck and what it states.
#[derive(Clone, Debug)]
pub struct Deck {
    pub text: String,
    /// `CPS8`, `CAX8` or `DC3D20`.
    pub element_type: &'static str,
    /// Heat into the model over [0, end] by the written `*DFLUX` values and amplitude,
    /// Σ_f q_f |Γ_f| ∫₀^end g dt, J, in brakefe's units (planar: per metre of depth;
    /// axisymmetric: the full revolution), with |Γ_f| = ∫ g dΓ by brakefe's face
    /// quadrature.
    pub heat_in: f64,
    /// The amplitude as written: (time, value).
    pub amplitude: Vec<(f64, f64)>,
    /// The approximations of this deck, also written in its header.
    pub notes: Vec<String>,
}

/// Build the deck of a meshed thermal model.
pub fn deck(ctx: &CaseContext, s: &ThermalSetup) -> Result<Deck, CaseError> {
    check_linear(ctx, s)?;
    let i = &s.inputs;
    let (element_type, thickness) = match &s.model {
        Model::Strip(m) => match m.geometry {
            StripGeometry::Planar => ("CPS8", Some(1.0)),
            StripGeometry::Axisymmetric => ("CAX8", None),
        },
        Model::Sector(_) => ("DC3D20", None),
        Model::Mesh(_) => {
            return Err(ctx.input_error(
                "model",
                "\"mesh\" cases are not exported yet (their mesh is already a Gmsh or \
                 CalculiX file); export supports \"strip2d\" and \"sector3d\"",
            ))
        }
    };
    let mut notes = Vec::new();
    if let Scheme::Bdf2 | Scheme::Theta { theta: ..1.0 } = i.scheme {
        notes.push(format!(
            "ccx integrates with backward Euler; this case uses {} in brakefe (results differ at O(dt))",
            scheme_name(i.scheme)
        ));
    }
    let face_values = flux_faces(ctx, s)?;
    if matches!(i.load.space, SpaceShape::Radial { .. }) {
        notes.push(
            "the pressure model's flux q = s*r is written per face as its mean over the face \
             (exact heat per face, second-order difference in its split over the face nodes)"
                .into(),
        );
    }
    let amplitude = amplitude_points(&i.load.time, i.end_time);
    let g_integral = piecewise_integral(&amplitude, i.end_time);
    let heat_in: f64 = face_values.iter().map(|f| f.value * f.measure).sum::<f64>() * g_integral;

    let mesh_text = to_inp_as(
        &s.mesh,
        &BTreeMap::new(),
        &InpOptions {
            element_type,
            all_nodes: Some(ALL_NODES),
            all_cells: Some(ALL_ELEMENTS),
        },
    )
    .ok_or_else(|| analysis(ctx, "a face of a face set is not a face of any element"))?;

    let mut d = String::new();
    let _ = writeln!(d, "*HEADING");
    let _ = writeln!(
        d,
        "brakefe {} case {}: {} {}, {} nodes, {} elements",
        env!("CARGO_PKG_VERSION"),
        i.name,
        s.model_name(),
        s.model.geometry_name(),
        s.mesh.num_nodes(),
        s.mesh.num_cells()
    );
    let _ = writeln!(
        d,
        "** units: m, s, K, W, J. Node id = brakefe mesh node + 1, element id = cell + 1."
    );
    let _ = writeln!(
        d,
        "** heat input of the *DFLUX x *AMPLITUDE below over [0, {}] s: {:.9e} J{}",
        i.end_time,
        heat_in,
        match s.geometry {
            Geometry::Planar { .. } => " per metre of depth",
            Geometry::Axisymmetric => " over the full revolution",
            Geometry::Solid => "",
        }
    );
    for n in &notes {
        let _ = writeln!(d, "** note: {n}");
    }
    d.push_str(&mesh_text);
    let _ = writeln!(d, "*MATERIAL, NAME={MATERIAL}");
    let _ = writeln!(d, "*CONDUCTIVITY\n{:?}", i.disc.conductivity);
    let _ = writeln!(d, "*SPECIFIC HEAT\n{:?}", i.disc.specific_heat);
    let _ = writeln!(d, "*DENSITY\n{:?}", i.disc.density);
    let _ = writeln!(
        d,
        "*SOLID SECTION, ELSET={ALL_ELEMENTS}, MATERIAL={MATERIAL}"
    );
    if let Some(t) = thickness {
        let _ = writeln!(d, "{t:?}");
    }
    let _ = writeln!(d, "*AMPLITUDE, NAME={AMPLITUDE}, TIME=TOTAL TIME");
    for (t, g) in &amplitude {
        let _ = writeln!(d, "{t:?}, {g:?}");
    }
    let _ = writeln!(d, "*INITIAL CONDITIONS, TYPE=TEMPERATURE");
    let _ = writeln!(d, "{ALL_NODES}, {:?}", i.initial_temperature);
    let dt = i.end_time / i.steps as f64;
    let _ = writeln!(d, "*STEP, INC={}", i.steps + 10);
    let _ = writeln!(d, "*HEAT TRANSFER, DIRECT");
    let _ = writeln!(d, "{dt:?}, {:?}", i.end_time);
    let _ = writeln!(d, "*DFLUX, AMPLITUDE={AMPLITUDE}");
    for f in &face_values {
        let _ = writeln!(d, "{}, S{}, {:?}", f.cell + 1, f.face + 1, f.value);
    }
    let h = i.convection.film_coefficient;
    if h > 0.0 {
        let _ = writeln!(d, "*FILM");
        for set in &s.convection_sets {
            let faces = owners(ctx, s, set)?;
            let _ = writeln!(d, "** {set}");
            for (e, k) in faces {
                let _ = writeln!(
                    d,
                    "{}, F{}, {:?}, {:?}",
                    e + 1,
                    k + 1,
                    i.convection.ambient,
                    h
                );
            }
        }
    }
    let _ = writeln!(d, "*NODE FILE, FREQUENCY={}", i.output_every);
    let _ = writeln!(d, "NT");
    let _ = writeln!(d, "*END STEP");
    Ok(Deck {
        text: d,
        element_type,
        heat_in,
        amplitude,
        notes,
    })
}

fn scheme_name(s: Scheme) -> String {
    match s {
        Scheme::Bdf2 => "bdf2".into(),
        Scheme::Theta { theta } => format!("theta = {theta}"),
    }
}

fn analysis(ctx: &CaseContext, reason: &str) -> CaseError {
    CaseError::Analysis {
        file: ctx.file.clone(),
        reason: format!("CalculiX export: {reason}"),
    }
}

/// The deck writes the linear model only: the nonlinear inputs are refused by key.
fn check_linear(ctx: &CaseContext, s: &ThermalSetup) -> Result<(), CaseError> {
    let i = &s.inputs;
    let refuse = |key: &str, what: &str| {
        Err(ctx.input_error(
            key,
            format!("{what} is not exported to CalculiX (the export writes the linear model)"),
        ))
    };
    if i.disc.is_temperature_dependent() {
        return refuse("disc.material", "a temperature-dependent material");
    }
    if !i.radiation.is_empty() {
        return refuse("radiation", "radiation");
    }
    if i.convection.speed_law.is_some() {
        return refuse("convection.speed_law", "a speed-dependent film coefficient");
    }
    if i.cycle.is_some() {
        return refuse("load.cycle", "a duty cycle");
    }
    Ok(())
}

/// (cell, local face) of each face of a face set.
fn owners(
    ctx: &CaseContext,
    s: &ThermalSetup,
    set: &str,
) -> Result<Vec<(usize, usize)>, CaseError> {
    let fs = s
        .mesh
        .face_sets
        .get(set)
        .ok_or_else(|| analysis(ctx, &format!("the mesh has no face set `{set}`")))?;
    face_owners(&s.mesh, fs).ok_or_else(|| {
        analysis(
            ctx,
            &format!("a face of `{set}` is not a face of any element"),
        )
    })
}

/// One `*DFLUX` line: the face, its value q_f and its measure |Γ_f| = ∫ g dΓ.
#[derive(Clone, Copy, Debug)]
pub struct FaceFlux {
    pub cell: usize,
    pub face: usize,
    pub value: f64,
    pub measure: f64,
}

/// The flux of every pad-band face: q_f = ∫ q̂ g dΓ / ∫ g dΓ by brakefe's face rule.
fn flux_faces(ctx: &CaseContext, s: &ThermalSetup) -> Result<Vec<FaceFlux>, CaseError> {
    let set = "pad_band";
    let cells = owners(ctx, s, set)?;
    let fk = s.mesh.face_kind();
    let shape = face_shape(fk);
    let table = ShapeTable::new(shape, Rule::gauss(shape, s.face_points));
    let radius_of = s.model.radius_of();
    let mut mapped = Mapped::default();
    let mut out = Vec::with_capacity(cells.len());
    for (face, (cell, k)) in s.mesh.face_sets[set].iter(fk).zip(cells) {
        let nodes: Vec<[f64; 3]> = face.iter().map(|&p| s.mesh.coords[p]).collect();
        map_face(&table, &nodes, s.geometry, &mut mapped).map_err(|_| {
            analysis(
                ctx,
                &format!("degenerate pad-band face of element {}", cell + 1),
            )
        })?;
        let measure: f64 = mapped.dmeasure.iter().sum();
        let value = match s.inputs.load.space {
            SpaceShape::Uniform { q0 } => q0,
            ref space => {
                let q: f64 = mapped
                    .x
                    .iter()
                    .zip(&mapped.dmeasure)
                    .map(|(x, w)| space.eval(radius_of(x)) * w)
                    .sum();
                q / measure
            }
        };
        out.push(FaceFlux {
            cell,
            face: k,
            value,
            measure,
        });
    }
    Ok(out)
}

/// g(t) as `*AMPLITUDE` points on [0, end], strictly increasing in time, linear between
/// them as CalculiX interpolates (and constant after the last).
pub fn amplitude_points(g: &TimeShape, end: f64) -> Vec<(f64, f64)> {
    let eps = 1e-9 * end;
    let mut pts: Vec<(f64, f64)> = Vec::new();
    match g {
        TimeShape::LinearDecay { stop } => {
            pts.push((0.0, 1.0));
            pts.push((*stop, 0.0));
        }
        TimeShape::Table(rows) => {
            let (t0, v0) = rows[0];
            if t0 > 0.0 {
                pts.push((0.0, 0.0));
                if v0 != 0.0 {
                    pts.push(((t0 - eps).max(0.5 * t0), 0.0));
                }
            }
            for &(t, v) in rows {
                match pts.last() {
                    // a step: the second row a hair later (left-continuous at t)
                    Some(&(tl, _)) if t <= tl => pts.push((tl + eps, v)),
                    _ => pts.push((t, v)),
                }
            }
            let &(tl, vl) = pts.last().expect("a table has rows");
            if vl != 0.0 {
                pts.push((tl + eps, 0.0));
            }
        }
    }
    let &(tl, _) = pts.last().expect("points");
    if tl < end {
        pts.push((end, 0.0));
    }
    pts
}

/// ∫₀^end of the piecewise-linear function through `pts` (constant after the last).
pub fn piecewise_integral(pts: &[(f64, f64)], end: f64) -> f64 {
    let mut sum = 0.0;
    for w in pts.windows(2) {
        let ((a, ga), (b, gb)) = (w[0], w[1]);
        if end <= a {
            break;
        }
        let b1 = b.min(end);
        let gb1 = ga + (gb - ga) * (b1 - a) / (b - a);
        sum += 0.5 * (ga + gb1) * (b1 - a);
    }
    if let Some(&(tl, gl)) = pts.last() {
        if end > tl {
            sum += gl * (end - tl);
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> CaseContext {
        CaseContext {
            file: "case.toml".into(),
            out_dir: "out".into(),
        }
    }

    /// A small strip case (flux model, 10 × 2 elements) with `extra` appended.
    fn strip(geometry: &str, load: &str, extra: &str) -> String {
        format!(
            "name = 't'\nmodel = 'strip2d'\ngeometry = '{geometry}'\n[disc]\n[pad]\neffective_radius = 0.08\n\
             [load]\n{load}\n[time]\nsteps = 4\n[mesh]\nradial_elements = 10\n{extra}"
        )
    }

    const FLUX: &str = "model = 'flux'\npeak_flux = 1e5\nduration = 4.0";

    /// The deck of a uniform flux: the element type, one `*DFLUX` line per pad-band face
    /// at q₀, one `*FILM` line per convecting face, and a heat input equal to the exact
    /// ∫∫ q dA dt of the load (q₀ · band width · unit depth · t_d/2).
    #[test]
    fn uniform_flux_deck() {
        let s = crate::thermal::setup(&ctx(), &strip("planar", FLUX, "")).unwrap();
        let d = deck(&ctx(), &s).unwrap();
        assert!(d.text.contains("*ELEMENT, TYPE=CPS8, ELSET=EALL"));
        assert!(d
            .text
            .contains("*SOLID SECTION, ELSET=EALL, MATERIAL=DISC\n1.0\n"));
        let lines = |kw: &str| {
            let start = d.text.find(kw).unwrap() + kw.len() + 1;
            d.text[start..]
                .lines()
                .take_while(|l| !l.starts_with('*') || l.starts_with("**"))
                .filter(|l| !l.starts_with("**"))
                .collect::<Vec<_>>()
        };
        let flux = lines("*DFLUX, AMPLITUDE=BRAKING");
        let fk = s.mesh.face_kind();
        assert_eq!(flux.len(), s.mesh.face_sets["pad_band"].len(fk));
        assert!(flux.iter().all(|l| l.ends_with(", 100000.0")), "{flux:?}");
        let film: usize = s
            .convection_sets
            .iter()
            .map(|n| s.mesh.face_sets[n].len(fk))
            .sum();
        assert_eq!(lines("*FILM").len(), film);
        let exact = 1e5 * 0.025 * 1.0 * 2.0;
        assert!(
            (d.heat_in - exact).abs() < 1e-9 * exact,
            "{} vs {exact}",
            d.heat_in
        );
        assert!(
            d.notes.iter().any(|n| n.contains("backward Euler")),
            "bdf2 default noted"
        );
        // axisymmetric: CAX8, no thickness line, heat over the full revolution
        let s = crate::thermal::setup(&ctx(), &strip("axisymmetric", FLUX, "")).unwrap();
        let d = deck(&ctx(), &s).unwrap();
        assert!(d.text.contains("*ELEMENT, TYPE=CAX8, ELSET=EALL"));
        assert!(d.text.contains("MATERIAL=DISC\n*AMPLITUDE"));
        let exact = 1e5 * std::f64::consts::PI * (0.0925f64.powi(2) - 0.0675f64.powi(2)) * 2.0;
        assert!(
            (d.heat_in - exact).abs() < 1e-9 * exact,
            "{} vs {exact}",
            d.heat_in
        );
    }

    /// The nonlinear inputs are refused with their key.
    #[test]
    fn nonlinear_inputs_are_refused_by_key() {
        for (extra, key) in [
            ("[[radiation]]\nemissivity = 0.5\n", "radiation"),
            (
                "[convection]\nspeed_law = { coefficient = 5.0, exponent = 0.8 }\n",
                "convection.speed_law",
            ),
        ] {
            let load =
                "model = 'vehicle'\nmass = 191.0\nspeed_kmph = 60.0\nrear_load_fraction = 0.6283";
            let text =
                strip("planar", load, extra).replace("[time]\n", "[time]\nscheme = 'theta'\n");
            let s = crate::thermal::setup(&ctx(), &text).unwrap();
            match deck(&ctx(), &s) {
                Err(CaseError::Input { key: k, reason, .. }) => {
                    assert_eq!(k, key);
                    assert!(reason.contains("not exported"), "{reason}");
                }
                other => panic!("{key}: {other:?}"),
            }
        }
    }

    /// The amplitude reproduces g at its breakpoints and just after each step, and its
    /// integral equals the shape's exact integral.
    #[test]
    fn amplitude_matches_the_time_shape() {
        let d = TimeShape::LinearDecay { stop: 4.0 };
        let p = amplitude_points(&d, 6.0);
        assert_eq!(p, vec![(0.0, 1.0), (4.0, 0.0), (6.0, 0.0)]);
        assert_eq!(piecewise_integral(&p, 6.0), d.integral_to(6.0));
        assert!((piecewise_integral(&p, 3.0) - d.integral_to(3.0)).abs() < 1e-15);
        let s = TimeShape::Table(vec![(1.0, 10.0), (2.0, 10.0), (2.0, 4.0), (3.0, 4.0)]);
        let p = amplitude_points(&s, 5.0);
        let at = |t: f64| {
            let w = p.windows(2).find(|w| w[0].0 <= t && t <= w[1].0).unwrap();
            w[0].1 + (w[1].1 - w[0].1) * (t - w[0].0) / (w[1].0 - w[0].0)
        };
        for t in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0] {
            assert!(
                (at(t) - s.eval(t)).abs() < 1e-6,
                "t = {t}: {} vs {}",
                at(t),
                s.eval(t)
            );
        }
        assert!(p.windows(2).all(|w| w[1].0 > w[0].0), "{p:?}");
        let exact = s.integral_to(5.0);
        assert!((piecewise_integral(&p, 5.0) - exact).abs() < 1e-7 * exact);
    }
}
