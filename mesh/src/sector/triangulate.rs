//! Constrained Delaunay triangulation of the sector with spade, refined against the size
//! field H(p) and a minimum angle.
//!
//! Why our own refinement loop instead of `ConstrainedDelaunayTriangulation::refine`:
//! - spade's `exclude_outer_faces` decides inside/outside by the parity of constraint
//!   crossings; the pad-band circles are interior constraint curves, so the band region
//!   (reachable from outside across a cut line with one crossing, or from the inner region
//!   with two) is classified inconsistently; without `exclude_outer_faces` spade refines
//!   holes and the outside, and refining with an angle limit but without
//!   `exclude_outer_faces` panicked inside spade.
//! - spade splits constraint edges on the chord; we split them on the true curve.
//! - spade's area bound is uniform; we need the graded size field around the holes.
//!
//! The loop is Ruppert's algorithm restricted to what this geometry needs. A face is in
//! the domain if its centroid is (the analytic test [`Domain::inside`]; the sagitta of a
//! boundary chord is far smaller than a triangle's height, so centroids never straddle).
//! A domain face is *bad* if its circumradius R exceeds 0.7 H(centroid) (an equilateral
//! triangle of edge H has R = 0.577 H) or its smallest angle is below [`MIN_ANGLE_DEG`]
//! (R / ℓ_min > 1 / (2 sin α)) while it is not already far below the target size. Its
//! circumcentre c is inserted unless c encroaches a constraint segment (lies in its
//! diametral circle), in which case the segment is split at its curve midpoint, or c is
//! outside the domain / too close to an existing vertex, in which case it is skipped.
//! Passes repeat until no bad face is left (`complete`) or a pass limit is reached.

use super::geometry::{dist, Boundary, Domain, Tag, VKind};
use crate::MeshError;
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, PositionInTriangulation, Triangulation};
use std::collections::HashMap;

pub const MIN_ANGLE_DEG: f64 = 28.0;
const MAX_PASSES: usize = 80;

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// Triangles of the domain (counter-clockwise) with vertex kinds and the curve tags of
/// the constraint edges.
pub struct TriMesh {
    pub pts: Vec<[f64; 2]>,
    pub kinds: Vec<VKind>,
    pub tris: Vec<[usize; 3]>,
    pub edge_tags: HashMap<(usize, usize), Tag>,
    pub complete: bool,
    pub passes: usize,
}

pub fn key(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

struct Segments {
    list: Vec<(usize, usize, Tag, bool)>,
    by_edge: HashMap<(usize, usize), usize>,
    grid: HashMap<(i64, i64), Vec<usize>>,
    cell: f64,
}

impl Segments {
    /// The boundary segments, bucketed on a grid of cell size = the longest segment.
    fn from_boundary(pts: &[[f64; 2]], segs: &[(usize, usize, Tag)]) -> Self {
        let max_len = segs
            .iter()
            .map(|s| dist(pts[s.0], pts[s.1]))
            .fold(0.0, f64::max);
        let mut sg = Segments {
            list: Vec::new(),
            by_edge: HashMap::new(),
            grid: HashMap::new(),
            cell: max_len.max(1e-12),
        };
        for &(a, bb, tag) in segs {
            sg.add(pts, a, bb, tag);
        }
        sg
    }
    fn cell_of(&self, p: [f64; 2]) -> (i64, i64) {
        (
            (p[0] / self.cell).floor() as i64,
            (p[1] / self.cell).floor() as i64,
        )
    }
    fn add(&mut self, pts: &[[f64; 2]], a: usize, b: usize, tag: Tag) {
        let id = self.list.len();
        self.list.push((a, b, tag, true));
        self.by_edge.insert(key(a, b), id);
        let m = [0.5 * (pts[a][0] + pts[b][0]), 0.5 * (pts[a][1] + pts[b][1])];
        let c = self.cell_of(m);
        self.grid.entry(c).or_default().push(id);
    }
    /// A live segment whose diametral circle contains `p`.
    fn encroached(&self, pts: &[[f64; 2]], p: [f64; 2]) -> Option<usize> {
        let (ci, cj) = self.cell_of(p);
        for di in -1..=1 {
            for dj in -1..=1 {
                let Some(ids) = self.grid.get(&(ci + di, cj + dj)) else {
                    continue;
                };
                for &id in ids {
                    let (a, b, _, alive) = self.list[id];
                    if !alive {
                        continue;
                    }
                    let (pa, pb) = (pts[a], pts[b]);
                    let m = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
                    if dist(m, p) < 0.5 * dist(pa, pb) {
                        return Some(id);
                    }
                }
            }
        }
        None
    }
}

fn circumcircle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<([f64; 2], f64)> {
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let d = 2.0 * (bx * cy - by * cx);
    if d.abs() < 1e-300 {
        return None;
    }
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    Some(([a[0] + ux, a[1] + uy], ux.hypot(uy)))
}

fn centroid(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 2] {
    [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0]
}

/// A face belongs to the domain if its centroid does and it is not a rounding-level sliver
/// (three nearly collinear points along a straight cut line, whose centroid sits on the
/// line within rounding).
fn in_domain(dom: &Domain, a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    let area2 = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs();
    let l2 = dist(a, b).max(dist(b, c)).max(dist(c, a)).powi(2);
    area2 > 1e-8 * l2 && dom.inside(centroid(a, b, c))
}

fn pos(cdt: &Cdt, v: usize) -> [f64; 2] {
    let p = cdt.vertex(FixedVertexHandle::from_index(v)).position();
    [p.x, p.y]
}

/// Triangulate and refine. `max_vertices` bounds the work (element budget).
pub fn triangulate(dom: &Domain, b: Boundary, max_vertices: usize) -> Result<TriMesh, MeshError> {
    let Boundary {
        mut pts,
        mut kinds,
        segs,
    } = b;
    let mut cdt = constrained_triangulation(&pts, &segs)?;
    let mut sg = Segments::from_boundary(&pts, &segs);
    let ratio_limit = 0.5 / MIN_ANGLE_DEG.to_radians().sin();
    let mut complete = false;
    let mut passes = 0;
    while passes < MAX_PASSES {
        passes += 1;
        let mut bad = bad_faces(dom, &cdt, ratio_limit);
        if bad.is_empty() {
            complete = true;
            break;
        }
        if cdt.num_vertices() > max_vertices {
            break;
        }
        bad.sort_by(|x, y| y.priority.total_cmp(&x.priority));
        let mut changed = 0;
        for face in bad {
            if refine_face(dom, &mut cdt, &mut sg, &mut pts, &mut kinds, &face)? {
                changed += 1;
            }
        }
        if changed == 0 {
            // Every remaining bad face is protected (small input angle) or its centre
            // cannot be placed: stop, reported as incomplete.
            break;
        }
    }

    let tris = domain_triangles(dom, &cdt);
    for (i, p) in pts.iter_mut().enumerate() {
        *p = pos(&cdt, i);
    }
    let edge_tags = sg
        .list
        .iter()
        .filter(|s| s.3)
        .map(|s| (key(s.0, s.1), s.2))
        .collect();
    Ok(TriMesh {
        pts,
        kinds,
        tris,
        edge_tags,
        complete,
        passes,
    })
}

/// The constrained Delaunay triangulation of the boundary points and segments; an
/// error if segments cross or points coincide.
fn constrained_triangulation(
    pts: &[[f64; 2]],
    segs: &[(usize, usize, Tag)],
) -> Result<Cdt, MeshError> {
    let vertices: Vec<Point2<f64>> = pts.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let edges: Vec<[usize; 2]> = segs.iter().map(|s| [s.0, s.1]).collect();
    let mut conflicts = 0;
    let cdt = Cdt::try_bulk_load_cdt(vertices, edges, |_| conflicts += 1)
        .map_err(|e| MeshError::Failed(format!("constrained triangulation: {e:?}")))?;
    if conflicts > 0 || cdt.num_vertices() != pts.len() {
        return Err(MeshError::Failed(format!(
            "boundary discretisation self-intersects ({conflicts} crossing segments, {} \
             duplicate points); increase the clearance between holes, rims and band edges",
            pts.len() - cdt.num_vertices()
        )));
    }
    Ok(cdt)
}

/// A domain face to refine.
struct BadFace {
    /// R/H for a face too large, 0 for one only too skinny (refined last).
    priority: f64,
    circumcentre: [f64; 2],
    /// H at the centroid.
    h: f64,
    circumradius: f64,
    /// A vertex of the face, the hint for locating the circumcentre.
    hint: usize,
}

/// The bad domain faces: circumradius R > 0.7 H(centroid), or smallest angle below
/// [`MIN_ANGLE_DEG`] (R > `ratio_limit` ℓ_min) while R > 0.2 H.
fn bad_faces(dom: &Domain, cdt: &Cdt, ratio_limit: f64) -> Vec<BadFace> {
    let mut bad = Vec::new();
    for f in cdt.inner_faces() {
        let vs = f.vertices();
        let [a, b, c] = vs.map(|v| {
            let p = v.position();
            [p.x, p.y]
        });
        if !in_domain(dom, a, b, c) {
            continue;
        }
        let g = centroid(a, b, c);
        let Some((cc, r)) = circumcircle(a, b, c) else {
            continue;
        };
        let h = dom.h_tri(g);
        let lmin = dist(a, b).min(dist(b, c)).min(dist(c, a));
        let size_bad = r > 0.7 * h;
        let angle_bad = r > ratio_limit * lmin && r > 0.2 * h;
        if size_bad || angle_bad {
            bad.push(BadFace {
                priority: if size_bad { r / h } else { 0.0 },
                circumcentre: cc,
                h,
                circumradius: r,
                hint: vs[0].fix().index(),
            });
        }
    }
    bad
}

/// One Ruppert step for a bad face: split the constraint segment its circumcentre
/// encroaches (if longer than 0.1 H), or insert the circumcentre unless it is outside
/// the domain or closer than R/2 to a vertex of the face it falls in. Returns whether
/// the mesh changed.
fn refine_face(
    dom: &Domain,
    cdt: &mut Cdt,
    sg: &mut Segments,
    pts: &mut Vec<[f64; 2]>,
    kinds: &mut Vec<VKind>,
    face: &BadFace,
) -> Result<bool, MeshError> {
    let (cc, h, r) = (face.circumcentre, face.h, face.circumradius);
    if let Some(id) = sg.encroached(pts, cc) {
        let (a, b, _, _) = sg.list[id];
        if dist(pts[a], pts[b]) > 0.1 * h {
            split_segment(dom, cdt, sg, pts, kinds, id)?;
            return Ok(true);
        }
        return Ok(false);
    }
    if !dom.inside(cc) {
        return Ok(false);
    }
    let hint = FixedVertexHandle::from_index(face.hint);
    let near: Vec<usize> = match cdt.locate_with_hint(Point2::new(cc[0], cc[1]), hint) {
        PositionInTriangulation::OnFace(f) => cdt
            .face(f)
            .vertices()
            .iter()
            .map(|v| v.fix().index())
            .collect(),
        PositionInTriangulation::OnEdge(e) => cdt
            .directed_edge(e)
            .vertices()
            .iter()
            .map(|v| v.fix().index())
            .collect(),
        _ => return Ok(false),
    };
    if near.iter().any(|&v| dist(pos(cdt, v), cc) < 0.5 * r) {
        return Ok(false);
    }
    let v = cdt
        .insert_with_hint(Point2::new(cc[0], cc[1]), hint)
        .map_err(|e| MeshError::Failed(format!("vertex insertion: {e:?}")))?;
    if v.index() == pts.len() {
        pts.push(cc);
        kinds.push(VKind::Free);
        return Ok(true);
    }
    Ok(false)
}

/// The faces whose centroid is in the domain, as vertex triples.
fn domain_triangles(dom: &Domain, cdt: &Cdt) -> Vec<[usize; 3]> {
    let mut tris = Vec::new();
    for f in cdt.inner_faces() {
        let vs = f.vertices().map(|v| v.fix().index());
        let [a, b, c] = vs.map(|v| pos(cdt, v));
        if in_domain(dom, a, b, c) {
            tris.push(vs);
        }
    }
    tris
}

/// Split constraint segment `id` at the midpoint of its curve.
fn split_segment(
    dom: &Domain,
    cdt: &mut Cdt,
    sg: &mut Segments,
    pts: &mut Vec<[f64; 2]>,
    kinds: &mut Vec<VKind>,
    id: usize,
) -> Result<(), MeshError> {
    let (a, b, tag, _) = sg.list[id];
    let m = dom.curve_mid(tag, pts[a], pts[b]);
    let (ha, hb) = (
        FixedVertexHandle::from_index(a),
        FixedVertexHandle::from_index(b),
    );
    let edge = cdt
        .get_edge_from_neighbors(ha, hb)
        .map(|e| e.as_undirected().fix())
        .ok_or_else(|| MeshError::Failed("constraint edge lost during refinement".into()))?;
    cdt.remove_constraint_edge(edge);
    sg.list[id].3 = false;
    sg.by_edge.remove(&key(a, b));
    let v = cdt
        .insert_with_hint(Point2::new(m[0], m[1]), ha)
        .map_err(|e| MeshError::Failed(format!("vertex insertion: {e:?}")))?;
    let v = v.index();
    if v != pts.len() {
        return Err(MeshError::Failed(
            "curve split point coincides with an existing vertex".into(),
        ));
    }
    pts.push(m);
    kinds.push(VKind::Curve(tag));
    for (p, q) in [(a, v), (v, b)] {
        let hp = FixedVertexHandle::from_index(p);
        let hq = FixedVertexHandle::from_index(q);
        if cdt.try_add_constraint(hp, hq).is_empty() {
            return Err(MeshError::Failed(format!(
                "cannot restore constraint on {tag:?} after a split"
            )));
        }
        sg.add(pts, p, q, tag);
    }
    Ok(())
}
