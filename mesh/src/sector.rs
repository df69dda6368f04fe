//! Vented 1/6-sector mesher (`docs/physics.md#sector`): an annular sector with circular
//! through-holes, meshed in the plane with spade, converted to quads, elevated to Quad8
//! and extruded through the half thickness into Hex20 bricks.
//!
//! Glossary
//! - (x, y): the disc plane, r = √(x² + y²), θ = atan2(y, x) ∈ [0, Θ], Θ = `angle_deg`;
//!   z: axial, 0 = friction face, `half_thickness` = mid-plane (`coords = [x, y, z]`).
//! - r₁, r₂: the pad-band edges (`pad_band`), meshed as constraint curves so the flux
//!   boundary follows element edges.
//! - h(p): target element edge length, `size` away from holes, `size · hole_size_ratio` at
//!   a hole wall, linear in between (see module `geometry`); τ: `chord_tolerance`.
//! - n_l: `layers`, bricks through the half thickness.
//!
//! Pipeline
//! 1. `geometry`: rims, cut lines, hole walls and band circles split at their mutual
//!    intersections and discretised with segment length ≤ min(2h, chord with sagitta τ).
//! 2. `triangulate`: spade constrained Delaunay triangulation, refined by our own
//!    size-field/angle loop (why not `refine()`: see that module).
//! 3. `quads`: triangle pairs merged, every polygon split through its centroid and edge
//!    midpoints into quads, Laplacian smoothing of free vertices with an inversion guard.
//! 4. Quad8: one mid-side node per edge, on the true arc for curved edges.
//! 5. Extrusion into Hex20, z-levels k h / n_l, VTK node order, det J > 0.
//! 6. Face sets (Quad8, outward normals, [`crate::shape::HEX20_FACES`] order): `pad_band`,
//!    `friction_face_free`, `friction_face` (their union), `mid_plane`, `cut_face_0`,
//!    `cut_face_1`, `inner_rim`, `outer_rim`, `hole_walls`; node sets of the same names.
//!
//! Θ = 360° meshes the full annulus (closed rims, no cut lines; the cut-face sets are
//! empty). Clearance c = max(h_w / 2, 4τ), h_w = `size · hole_size_ratio`: holes must keep
//! c from rims, cut lines and each other and must not be within c of tangency with a band
//! circle (a grazing crossing would leave slivers); a band edge is either on a rim or at
//! least c from it, and the band is at least c wide.

mod geometry;
mod quads;
mod triangulate;

use crate::quality::{check_not_inverted, quality, total_measure, QualityReport};
use crate::shape::HEX20_FACES;
use crate::strip::node_sets_of;
use crate::{CellKind, FaceSet, Mesh, MeshError};
use geometry::{dist, polar, Domain, Tag};
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};
use std::f64::consts::PI;

pub use geometry::GRADING_DIAMETERS;

/// Upper bound of `mesh.max_elements` (bricks). The default 4 mm sector (6 446 bricks,
/// 36 982 nodes) peaks at ~0.2 GB, ~30 kB per brick with the thermal solve; 2 000 000
/// bricks is the size whose Cholesky factor stays of the order of the factor memory
/// limit of the solver.
pub const MAX_ELEMENTS_CAP: usize = 2_000_000;

/// Absolute floor of a curved feature (hole diameter, inner radius), m: 0.1 mm.
pub const MIN_FEATURE: f64 = 1e-4;

/// A curved feature (hole diameter, inner radius) must also be at least this many chord
/// tolerances, so its wall is a real arc rather than a polygon of chord-sized sides.
pub const MIN_FEATURE_CHORDS: f64 = 10.0;

/// A circular through-hole: centre at polar (r, θ), diameter in m.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Hole {
    pub r: f64,
    pub theta_deg: f64,
    pub diameter: f64,
}

/// Input of [`sector`]. Lengths in m.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SectorSpec {
    pub r_inner: f64,
    pub r_outer: f64,
    pub half_thickness: f64,
    /// Sector angle Θ in degrees, (0, 360].
    pub angle_deg: f64,
    pub holes: Vec<Hole>,
    /// `(r1, r2)`: the pad band, exact mesh lines.
    pub pad_band: (f64, f64),
    /// Target edge length away from holes.
    pub size: f64,
    /// Size at a hole wall = `size · hole_size_ratio`, 0 < ratio ≤ 1, growing linearly back
    /// to `size` over [`GRADING_DIAMETERS`] hole diameters.
    pub hole_size_ratio: f64,
    /// Largest chord sagitta when discretising arcs.
    pub chord_tolerance: f64,
    /// Brick layers through the half thickness.
    pub layers: usize,
    /// Budget: error if the mesh would have more bricks.
    pub max_elements: usize,
}

impl SectorSpec {
    /// The default of `docs/physics.md#sector`: 60° sector of the 40–125 mm disc, 3 mm
    /// half thickness, four Ø 6 mm holes at (60 mm, 12°), (75, 24°), (90, 36°),
    /// (105, 48°), pad band of the unladen VBF case (r_e = 55 mm, w = 25 mm). Mesh sizes
    /// are brakefe choices.
    pub fn seed_default() -> SectorSpec {
        SectorSpec {
            r_inner: 0.040,
            r_outer: 0.125,
            half_thickness: 0.003,
            angle_deg: 60.0,
            holes: [(0.060, 12.0), (0.075, 24.0), (0.090, 36.0), (0.105, 48.0)]
                .into_iter()
                .map(|(r, theta_deg)| Hole {
                    r,
                    theta_deg,
                    diameter: 0.006,
                })
                .collect(),
            pad_band: (0.0425, 0.0675),
            size: 0.004,
            hole_size_ratio: 0.25,
            chord_tolerance: 2e-5,
            layers: 2,
            max_elements: 200_000,
        }
    }
}

/// What [`sector`] built, with its quality and the area check.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SectorReport {
    pub triangles: usize,
    pub quads: usize,
    pub bricks: usize,
    pub nodes: usize,
    /// The refinement loop ended with no face above the size or below the angle target.
    pub refinement_complete: bool,
    pub refinement_passes: usize,
    /// Of the Hex20 mesh.
    pub quality: QualityReport,
    /// Of the Quad8 section (angles in the plane).
    pub quality_2d: QualityReport,
    /// ∫ dA of the Quad8 section (3×3 Gauss).
    pub area_2d: f64,
    /// Θ/2 (r_o² − r_i²) − Σ π R².
    pub exact_area_2d: f64,
    /// Conservative bound for |area_2d − exact_area_2d|: (2/3) τ × curved boundary length
    /// (the polygon bound; the quadratic edges are far more accurate).
    pub area_error_bound: f64,
    pub volume: f64,
    pub mesh_seconds: f64,
}

fn positive(key: &str, v: f64) -> Result<(), MeshError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(MeshError::input(
            key,
            format!("must be positive and finite, got {v}"),
        ))
    }
}

fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    dist(p, [a[0] + t * dx, a[1] + t * dy])
}

/// Smallest allowed gap between holes, rims, cut lines and band edges: half the wall
/// element size, and at least 4 chord tolerances (so boundary chords never cross).
fn clearance(s: &SectorSpec) -> f64 {
    (0.5 * s.size * s.hole_size_ratio).max(4.0 * s.chord_tolerance)
}

/// Smallest hole diameter / inner radius the mesher resolves:
/// max([`MIN_FEATURE`], [`MIN_FEATURE_CHORDS`] · τ).
fn min_feature(s: &SectorSpec) -> f64 {
    MIN_FEATURE.max(MIN_FEATURE_CHORDS * s.chord_tolerance)
}

/// `v` (a hole diameter or the inner radius under `key`) is at least [`min_feature`].
fn check_feature(s: &SectorSpec, key: &str, what: &str, v: f64) -> Result<(), MeshError> {
    let min = min_feature(s);
    if v < min {
        return Err(MeshError::input(
            key,
            format!(
                "{what} {v:e} m is below the smallest feature the mesher resolves, \
                 {min:e} m = max({MIN_FEATURE:e} m, {MIN_FEATURE_CHORDS} × mesh.chord_tolerance)"
            ),
        ));
    }
    Ok(())
}

/// Check a sector spec before meshing: dimensions and mesh parameters, the pad band
/// against the rims, then each hole; every gap at least [`clearance`].
fn validate(s: &SectorSpec) -> Result<(), MeshError> {
    validate_dimensions(s)?;
    let gap = clearance(s);
    validate_pad_band(s, gap)?;
    let dom = Domain::new(s);
    for k in 0..s.holes.len() {
        validate_hole(s, &dom, k, gap)?;
    }
    Ok(())
}

/// Radii, thickness, sector angle in (0, 360]°, element size (≤ the radial width),
/// hole size ratio in (0, 1], chord tolerance, layers, element budget in
/// [1, [`MAX_ELEMENTS_CAP`]] and the inner radius at least [`min_feature`].
fn validate_dimensions(s: &SectorSpec) -> Result<(), MeshError> {
    positive("disc.inner_radius", s.r_inner)?;
    positive("disc.outer_radius", s.r_outer)?;
    if s.r_outer <= s.r_inner {
        return Err(MeshError::input(
            "disc.outer_radius",
            format!(
                "outer radius {} must exceed the inner radius {}",
                s.r_outer, s.r_inner
            ),
        ));
    }
    positive("disc.half_thickness", s.half_thickness)?;
    if !(s.angle_deg.is_finite() && s.angle_deg > 0.0 && s.angle_deg <= 360.0) {
        return Err(MeshError::input(
            "sector.angle",
            format!("must lie in (0, 360] degrees, got {}", s.angle_deg),
        ));
    }
    positive("mesh.size", s.size)?;
    if !(s.hole_size_ratio.is_finite() && s.hole_size_ratio > 0.0 && s.hole_size_ratio <= 1.0) {
        return Err(MeshError::input(
            "mesh.hole_size_ratio",
            format!("must lie in (0, 1], got {}", s.hole_size_ratio),
        ));
    }
    positive("mesh.chord_tolerance", s.chord_tolerance)?;
    if s.layers == 0 {
        return Err(MeshError::input("mesh.layers", "must be at least 1"));
    }
    if s.max_elements == 0 || s.max_elements > MAX_ELEMENTS_CAP {
        return Err(MeshError::input(
            "mesh.max_elements",
            format!(
                "must lie in [1, {MAX_ELEMENTS_CAP}] bricks, got {}",
                s.max_elements
            ),
        ));
    }
    check_feature(s, "disc.inner_radius", "inner radius", s.r_inner)?;
    if s.size > s.r_outer - s.r_inner {
        return Err(MeshError::input(
            "mesh.size",
            format!(
                "element size {} exceeds the radial width {} of the disc",
                s.size,
                s.r_outer - s.r_inner
            ),
        ));
    }
    Ok(())
}

/// The pad band [r1, r2] lies on the disc, each edge on a rim or at least `gap` from
/// it, and is at least `gap` wide.
fn validate_pad_band(s: &SectorSpec, gap: f64) -> Result<(), MeshError> {
    let (r1, r2) = s.pad_band;
    crate::check_pad_band(s.r_inner, s.r_outer, r1, r2)?;
    for (name, b) in [("r1", r1), ("r2", r2)] {
        for (rim, rr) in [("inner", s.r_inner), ("outer", s.r_outer)] {
            let d = (b - rr).abs();
            if d > 0.0 && d < gap {
                return Err(MeshError::input(
                    "pad",
                    format!(
                        "pad-band edge {name} = {b} is within {gap:.3e} m of the {rim} rim \
                         ({rr}); put it on the rim or move it away"
                    ),
                ));
            }
        }
    }
    if r2 - r1 < gap {
        return Err(MeshError::input(
            "pad",
            format!("pad band [{r1}, {r2}] is narrower than the clearance {gap:.3e} m"),
        ));
    }
    Ok(())
}

/// Hole `k` is finite, at least `gap` from the rims, the cut faces (sector < 360°) and
/// the earlier holes, and not within `gap` of tangency with a pad-band edge.
fn validate_hole(s: &SectorSpec, dom: &Domain, k: usize, gap: f64) -> Result<(), MeshError> {
    let full = s.angle_deg >= 360.0;
    let theta = s.angle_deg.to_radians();
    let h = &s.holes[k];
    let key = format!("sector.holes[{k}]");
    if !(h.r.is_finite() && h.theta_deg.is_finite()) {
        return Err(MeshError::input(key, "centre must be finite"));
    }
    positive(&key, h.diameter)?;
    check_feature(s, &format!("{key}.diameter"), "hole diameter", h.diameter)?;
    let rad = 0.5 * h.diameter;
    if h.r - rad - s.r_inner < gap || s.r_outer - h.r - rad < gap {
        return Err(MeshError::input(
            key,
            format!(
                "hole at r = {} with diameter {} touches or leaves a rim (needs a \
                 clearance of {gap:.3e} m from [{}, {}])",
                h.r, h.diameter, s.r_inner, s.r_outer
            ),
        ));
    }
    let c = polar(h.r, h.theta_deg.to_radians());
    if !full {
        let inside = h.theta_deg > 0.0 && h.theta_deg < s.angle_deg;
        let d0 = point_segment_distance(c, polar(s.r_inner, 0.0), polar(s.r_outer, 0.0));
        let d1 = point_segment_distance(c, polar(s.r_inner, theta), polar(s.r_outer, theta));
        if !inside || d0.min(d1) - rad < gap {
            return Err(MeshError::input(
                key,
                format!(
                    "hole at θ = {}° touches or leaves a cut face of the {}° sector \
                     (needs a clearance of {gap:.3e} m)",
                    h.theta_deg, s.angle_deg
                ),
            ));
        }
    }
    for (j, o) in s.holes.iter().enumerate().take(k) {
        let co = polar(o.r, o.theta_deg.to_radians());
        if dist(c, co) - rad - 0.5 * o.diameter < gap {
            return Err(MeshError::input(
                key,
                format!("hole overlaps or touches hole {j} (needs a clearance of {gap:.3e} m)"),
            ));
        }
    }
    for &rho in &dom.bands {
        if ((rho - h.r).abs() - rad).abs() < gap {
            return Err(MeshError::input(
                key,
                format!(
                    "hole wall is within {gap:.3e} m of tangency with the pad-band edge \
                     r = {rho}; move the hole or the band"
                ),
            ));
        }
    }
    Ok(())
}

/// `x` is finite and at most `limit` (a NaN or infinite estimate is over any budget).
fn within(x: f64, limit: f64) -> bool {
    x.is_finite() && x <= limit
}

/// Reject a spec whose estimated brick count (size field) exceeds twice the budget,
/// whose chord tolerance alone needs more boundary segments × layers than the budget, or
/// whose boundary-point bound ([`boundary_point_bound`]) × layers exceeds it. Every
/// comparison is written so that a non-finite estimate is refused too.
fn check_element_budget(spec: &SectorSpec, dom: &Domain) -> Result<(), MeshError> {
    let budget = spec.max_elements as f64;
    let layers = spec.layers as f64;
    let est = estimate_bricks(dom, spec.layers);
    if !within(est, 2.0 * budget) {
        return Err(MeshError::input(
            "mesh.max_elements",
            format!(
                "the requested sizes need about {est:.0} bricks, over the budget of {}",
                spec.max_elements
            ),
        ));
    }
    // Arc segments forced by the chord tolerance alone (before any size grading).
    let full_turn = if dom.full { 2.0 * PI } else { dom.angle };
    let mut arc_segments = full_turn * dom.r_i / dom.chord_limit(Tag::InnerRim)
        + full_turn * dom.r_o / dom.chord_limit(Tag::OuterRim);
    for (j, h) in dom.holes.iter().enumerate() {
        arc_segments += 2.0 * PI * h.r / dom.chord_limit(Tag::Hole(j));
    }
    for k in 0..dom.bands.len() {
        arc_segments += full_turn * dom.bands[k] / dom.chord_limit(Tag::Band(k));
    }
    if !within(arc_segments * layers, budget) {
        return Err(MeshError::input(
            "mesh.chord_tolerance",
            format!(
                "chord tolerance {} needs about {arc_segments:.0} boundary segments, more than \
                 the element budget {} allows",
                spec.chord_tolerance, spec.max_elements
            ),
        ));
    }
    let points = boundary_point_bound(dom);
    if !within(points * layers, budget) {
        return Err(MeshError::input(
            "mesh.max_elements",
            format!(
                "the boundary needs up to {points:.0} points (× {} layers), over the budget of \
                 {} bricks; coarsen mesh.size, mesh.hole_size_ratio or mesh.chord_tolerance",
                spec.layers, spec.max_elements
            ),
        ));
    }
    Ok(())
}

/// Upper bound of the number of boundary points `geometry::discretise` places, computed
/// before any allocation: a piece of length L gets N ≤ L / min(H_min, c_max) + 1 points
/// (at least 6 on a closed circle), H_min = 2 · size · hole_size_ratio the smallest
/// triangle edge of the size field and c_max the chord limit of its curve. Summed over
/// whole curves, plus 6 per possible piece (curves split at band × cut-line and band ×
/// hole breakpoints).
fn boundary_point_bound(dom: &Domain) -> f64 {
    let h_min = dom.size * dom.ratio * geometry::TRI_SCALE;
    let turn = if dom.full { 2.0 * PI } else { dom.angle };
    let per = |len: f64, tag: Tag| len / h_min.min(dom.chord_limit(tag));
    let nb = dom.bands.len() as f64;
    let nh = dom.holes.len() as f64;
    let mut n = per(turn * dom.r_i, Tag::InnerRim) + per(turn * dom.r_o, Tag::OuterRim);
    if !dom.full {
        n += 2.0 * per(dom.r_o - dom.r_i, Tag::Cut0);
    }
    for (j, h) in dom.holes.iter().enumerate() {
        n += per(2.0 * PI * h.r, Tag::Hole(j));
    }
    for (k, &rho) in dom.bands.iter().enumerate() {
        n += per(turn * rho, Tag::Band(k));
    }
    let pieces = 4.0 + 3.0 * nb + nh + 4.0 * nb * nh;
    n + 6.0 * pieces
}

/// The meshed 2D area A_h against the exact A = ½φ(r_o² − r_i²) − Σπr_h²: an error if
/// |A_h − A| exceeds ⅔ · chord tolerance · (length of the curved boundary). Returns
/// (A_h, A, bound).
fn check_area(spec: &SectorSpec, dom: &Domain, m2: &Mesh) -> Result<(f64, f64, f64), MeshError> {
    let curved: f64 = (if dom.full { 2.0 * PI } else { dom.angle }) * (dom.r_i + dom.r_o)
        + dom.holes.iter().map(|h| 2.0 * PI * h.r).sum::<f64>();
    let exact = 0.5 * dom.angle * (dom.r_o.powi(2) - dom.r_i.powi(2))
        - dom.holes.iter().map(|h| PI * h.r * h.r).sum::<f64>();
    let area_2d = total_measure(m2);
    let area_error_bound = 2.0 / 3.0 * spec.chord_tolerance * curved;
    if (area_2d - exact).abs() > area_error_bound {
        return Err(MeshError::Failed(format!(
            "meshed area {area_2d:.9e} differs from the exact {exact:.9e} by more than the \
             chord-tolerance bound {area_error_bound:.2e}"
        )));
    }
    Ok((area_2d, exact, area_error_bound))
}

/// Rough element count of the planned mesh, from the size field: triangles ≈ ∫ dA /
/// (√3/4 H²), about 2.2 quads per triangle after merging and splitting.
fn estimate_bricks(dom: &Domain, layers: usize) -> f64 {
    let n = 120;
    let (dr, dt) = ((dom.r_o - dom.r_i) / n as f64, dom.angle / n as f64);
    let mut tris = 0.0;
    for i in 0..n {
        let r = dom.r_i + (i as f64 + 0.5) * dr;
        for j in 0..n {
            let p = polar(r, (j as f64 + 0.5) * dt);
            if dom.holes.iter().all(|h| dist(p, h.c) > h.r) {
                let h = dom.h_tri(p);
                tris += r * dr * dt / (0.433 * h * h);
            }
        }
    }
    2.2 * tris * layers as f64
}

/// Mesh the vented sector described by `spec` with Hex20 bricks.
pub fn sector(spec: &SectorSpec) -> Result<(Mesh, SectorReport), MeshError> {
    let t0 = std::time::Instant::now();
    validate(spec)?;
    let dom = Domain::new(spec);
    check_element_budget(spec, &dom)?;
    let boundary = geometry::discretise(&dom);
    let cap = boundary.pts.len() + spec.max_elements / spec.layers;
    let tri = triangulate::triangulate(&dom, boundary, cap)?;
    let qm = quads::quadrangulate(&dom, &tri, true);

    let bricks = qm.quads.len() * spec.layers;
    if bricks > spec.max_elements {
        return Err(MeshError::input(
            "mesh.max_elements",
            format!(
                "the mesh has {bricks} bricks, over the budget of {}",
                spec.max_elements
            ),
        ));
    }
    let (m2, corner_count, quad_tags) = elevate(&dom, &qm);
    check_not_inverted(&m2)?;
    let hex = extrude(spec, &m2, corner_count, &quad_tags);
    check_not_inverted(&hex)?;

    let (area_2d, exact, area_error_bound) = check_area(spec, &dom, &m2)?;
    let report = SectorReport {
        triangles: tri.tris.len(),
        quads: qm.quads.len(),
        bricks: hex.num_cells(),
        nodes: hex.num_nodes(),
        refinement_complete: tri.complete,
        refinement_passes: tri.passes,
        quality: quality(&hex),
        quality_2d: quality(&m2),
        area_2d,
        exact_area_2d: exact,
        area_error_bound,
        volume: total_measure(&hex),
        mesh_seconds: t0.elapsed().as_secs_f64(),
    };
    Ok((hex, report))
}

/// Quad8 section: corners first (ids `0..corner_count`), then one mid-side node per edge.
/// Also returns, per quad, the curve tag of each of its 4 edges.
fn elevate(dom: &Domain, q: &quads::QuadMesh) -> (Mesh, usize, Vec<[Option<Tag>; 4]>) {
    let mut id = vec![usize::MAX; q.pts.len()];
    let mut coords = Vec::new();
    for quad in &q.quads {
        for &v in quad {
            if id[v] == usize::MAX {
                id[v] = coords.len();
                coords.push([q.pts[v][0], q.pts[v][1], 0.0]);
            }
        }
    }
    let corner_count = coords.len();
    let mut mids: HashMap<(usize, usize), usize> = HashMap::new();
    let mut cells = Vec::with_capacity(8 * q.quads.len());
    let mut tags = Vec::with_capacity(q.quads.len());
    for quad in &q.quads {
        let mut cell = [0; 8];
        let mut qt = [None; 4];
        for k in 0..4 {
            let (a, b) = (quad[k], quad[(k + 1) % 4]);
            cell[k] = id[a];
            let key = triangulate::key(a, b);
            let tag = q.edge_tags.get(&key).copied();
            qt[k] = tag;
            cell[4 + k] = *mids.entry(key).or_insert_with(|| {
                let p = match tag {
                    Some(t) => dom.curve_mid(t, q.pts[a], q.pts[b]),
                    None => [
                        0.5 * (q.pts[a][0] + q.pts[b][0]),
                        0.5 * (q.pts[a][1] + q.pts[b][1]),
                    ],
                };
                coords.push([p[0], p[1], 0.0]);
                coords.len() - 1
            });
        }
        cells.extend_from_slice(&cell);
        tags.push(qt);
    }
    let mesh = Mesh {
        kind: CellKind::Quad8,
        coords,
        cells,
        node_sets: BTreeMap::new(),
        face_sets: BTreeMap::new(),
    };
    (mesh, corner_count, tags)
}

/// Extrude the 2D Quad8 mesh through the half thickness into `spec.layers` Hex20 layers
/// (z = 0 friction face … z = half thickness mid-plane), with the named face sets.
fn extrude(spec: &SectorSpec, m2: &Mesh, nc: usize, tags: &[[Option<Tag>; 4]]) -> Mesh {
    let (n2, nl) = (m2.num_nodes(), spec.layers);
    let coords = extruded_coords(spec, m2, nc);
    let mut cells = Vec::with_capacity(20 * nl * m2.num_cells());
    let mut sets = empty_face_sets();
    for k in 0..nl {
        for (e, q) in m2.cell_iter().enumerate() {
            let h = brick_nodes(q, k, n2, nl, nc);
            cells.extend_from_slice(&h);
            add_brick_faces(&mut sets, spec, m2, q, &h, k, &tags[e]);
        }
    }
    let node_sets = node_sets_of(&sets);
    Mesh {
        kind: CellKind::Hex20,
        coords,
        cells,
        node_sets,
        face_sets: sets,
    }
}

/// Node coordinates of the extrusion: the 2D nodes at each level z_k = k Δz (the last
/// exactly the half thickness), then the first `nc` (corner) nodes at the layer
/// mid-heights (k + ½) Δz.
fn extruded_coords(spec: &SectorSpec, m2: &Mesh, nc: usize) -> Vec<[f64; 3]> {
    let (n2, nl) = (m2.num_nodes(), spec.layers);
    let dz = spec.half_thickness / nl as f64;
    let mut coords = Vec::with_capacity((nl + 1) * n2 + nl * nc);
    for k in 0..=nl {
        let z = if k == nl {
            spec.half_thickness
        } else {
            k as f64 * dz
        };
        coords.extend(m2.coords.iter().map(|p| [p[0], p[1], z]));
    }
    for k in 0..nl {
        let z = (k as f64 + 0.5) * dz;
        coords.extend(m2.coords[..nc].iter().map(|p| [p[0], p[1], z]));
    }
    coords
}

/// The face sets of the sector mesh, all empty.
fn empty_face_sets() -> BTreeMap<String, FaceSet> {
    let mut sets: BTreeMap<String, FaceSet> = BTreeMap::new();
    for name in [
        "pad_band",
        "friction_face_free",
        "friction_face",
        "mid_plane",
        "cut_face_0",
        "cut_face_1",
        "inner_rim",
        "outer_rim",
        "hole_walls",
    ] {
        sets.insert(name.to_string(), FaceSet::default());
    }
    sets
}

/// The 20 nodes of the brick over quad `q` in layer `k`: corners and edge midpoints
/// of the bottom and top levels, then the vertical mid-edge nodes.
fn brick_nodes(q: &[usize], k: usize, n2: usize, nl: usize, nc: usize) -> [usize; 20] {
    let level = |k: usize, i: usize| k * n2 + i;
    let middle = |k: usize, i: usize| (nl + 1) * n2 + k * nc + i;
    let mut h = [0; 20];
    for i in 0..4 {
        h[i] = level(k, q[i]);
        h[4 + i] = level(k + 1, q[i]);
        h[8 + i] = level(k, q[4 + i]);
        h[12 + i] = level(k + 1, q[4 + i]);
        h[16 + i] = middle(k, q[i]);
    }
    h
}

/// Add the boundary faces of brick `h` (over quad `q`, layer `k`) to the face sets:
/// the friction face (pad band or free, by the mean corner radius) in the first layer,
/// the mid-plane in the last, and the faces over tagged quad edges.
fn add_brick_faces(
    sets: &mut BTreeMap<String, FaceSet>,
    spec: &SectorSpec,
    m2: &Mesh,
    q: &[usize],
    h: &[usize; 20],
    k: usize,
    edge_tags: &[Option<Tag>; 4],
) {
    let (r1, r2) = spec.pad_band;
    let face = |f: usize| HEX20_FACES[f].map(|l| h[l]);
    let mut push = |name: &str, f: [usize; 8]| {
        if let Some(s) = sets.get_mut(name) {
            s.nodes.extend_from_slice(&f);
        }
    };
    if k == 0 {
        let rc = (0..4)
            .map(|i| m2.coords[q[i]][0].hypot(m2.coords[q[i]][1]))
            .sum::<f64>()
            / 4.0;
        let f = face(0);
        push("friction_face", f);
        push(
            if rc > r1 && rc < r2 {
                "pad_band"
            } else {
                "friction_face_free"
            },
            f,
        );
    }
    if k == spec.layers - 1 {
        push("mid_plane", face(1));
    }
    for (edge, tag) in edge_tags.iter().enumerate() {
        let name = match tag {
            Some(Tag::Cut0) => "cut_face_0",
            Some(Tag::Cut1) => "cut_face_1",
            Some(Tag::InnerRim) => "inner_rim",
            Some(Tag::OuterRim) => "outer_rim",
            Some(Tag::Hole(_)) => "hole_walls",
            Some(Tag::Band(_)) | None => continue,
        };
        push(name, face(2 + edge));
    }
}
