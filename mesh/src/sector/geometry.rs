//! Planar geometry of the vented sector: the curves bounding it, the size field and the
//! discretisation of every curve into constraint segments.
//!
//! Glossary
//! - curve: one of the inner/outer rim arcs, the two straight cut lines θ = 0 and θ = Θ,
//!   a hole circle, or a pad-band circle ρ = r₁, r₂ (an interior curve). [`Tag`] names it.
//! - breakpoint: a point shared by two curves (sector corners, band × cut line,
//!   band × hole wall); it is a fixed vertex ([`VKind::Corner`]).
//! - piece: the part of one curve between two consecutive breakpoints (or a whole closed
//!   circle); each piece is divided into segments.
//! - h(p): target final (quad) edge length,
//!   h = s · min_j [ k + (1 − k) · min(1, d_j / (G D_j)) ],
//!   s = `size`, k = `hole_size_ratio`, d_j the distance from p to the wall of hole j,
//!   D_j its diameter, G = [`GRADING_DIAMETERS`]: h grows linearly from k s at the wall
//!   to s at G diameters from it.
//! - H(p) = [`TRI_SCALE`] · h(p): the target triangle edge length; splitting a triangle
//!   into quads halves its edges.
//!
//! Segment count on a piece of length L: N = ⌈∫₀ᴸ ds / min(H, c_max)⌉, with
//! c_max = 2R sin(φ/2), φ = 2 acos(1 − τ/R) the largest arc angle whose sagitta
//! R (1 − cos(φ/2)) is at most the chord tolerance τ; points are placed where the integral
//! reaches k/N of its total (equidistribution), so segment lengths follow the size field.

use super::SectorSpec;
use std::f64::consts::{PI, TAU};

/// h reaches `size` this many hole diameters away from a hole wall.
pub const GRADING_DIAMETERS: f64 = 2.0;
/// Triangle edge length / final quad edge length.
pub const TRI_SCALE: f64 = 2.0;

/// The curve a vertex or segment lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tag {
    InnerRim,
    OuterRim,
    Cut0,
    Cut1,
    Hole(usize),
    Band(usize),
}

/// How a vertex may move during smoothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VKind {
    Free,
    Curve(Tag),
    Corner,
}

#[derive(Clone, Copy, Debug)]
pub struct HoleGeom {
    pub c: [f64; 2],
    pub r: f64,
}

/// The analytic planar domain and its size field.
#[derive(Clone, Debug)]
pub struct Domain {
    pub r_i: f64,
    pub r_o: f64,
    /// Sector angle in radians.
    pub angle: f64,
    /// `angle` is 360°: no cut lines, closed rims.
    pub full: bool,
    pub holes: Vec<HoleGeom>,
    /// Pad-band radii that are interior curves (a band edge on a rim is the rim).
    pub bands: Vec<f64>,
    pub size: f64,
    pub ratio: f64,
    pub tol: f64,
}

pub fn polar(r: f64, theta: f64) -> [f64; 2] {
    [r * theta.cos(), r * theta.sin()]
}

pub fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

impl Domain {
    pub fn new(s: &SectorSpec) -> Domain {
        let full = s.angle_deg >= 360.0;
        let eps = 1e-9 * s.r_outer;
        let mut bands: Vec<f64> = [s.pad_band.0, s.pad_band.1]
            .into_iter()
            .filter(|&b| b > s.r_inner + eps && b < s.r_outer - eps)
            .collect();
        bands.dedup();
        Domain {
            r_i: s.r_inner,
            r_o: s.r_outer,
            angle: s.angle_deg.to_radians(),
            full,
            holes: s
                .holes
                .iter()
                .map(|h| HoleGeom {
                    c: polar(h.r, h.theta_deg.to_radians()),
                    r: 0.5 * h.diameter,
                })
                .collect(),
            bands,
            size: s.size,
            ratio: s.hole_size_ratio,
            tol: s.chord_tolerance,
        }
    }

    /// Target final edge length h(p).
    pub fn h(&self, p: [f64; 2]) -> f64 {
        let mut f: f64 = 1.0;
        for hole in &self.holes {
            let d = (dist(p, hole.c) - hole.r).max(0.0);
            let t = (d / (GRADING_DIAMETERS * 2.0 * hole.r)).min(1.0);
            f = f.min(self.ratio + (1.0 - self.ratio) * t);
        }
        self.size * f
    }

    /// Target triangle edge length H(p).
    pub fn h_tri(&self, p: [f64; 2]) -> f64 {
        TRI_SCALE * self.h(p)
    }

    /// Is `p` strictly inside the true (curved) domain?
    pub fn inside(&self, p: [f64; 2]) -> bool {
        let r = p[0].hypot(p[1]);
        if r <= self.r_i || r >= self.r_o {
            return false;
        }
        if !self.full {
            let t = p[1].atan2(p[0]);
            let t = if t < 0.0 { t + TAU } else { t };
            if t <= 0.0 || t >= self.angle {
                return false;
            }
        }
        self.holes.iter().all(|h| dist(p, h.c) > h.r)
    }

    /// Centre and radius of an arc curve, `None` for the straight cut lines.
    pub fn arc(&self, tag: Tag) -> Option<([f64; 2], f64)> {
        match tag {
            Tag::InnerRim => Some(([0.0, 0.0], self.r_i)),
            Tag::OuterRim => Some(([0.0, 0.0], self.r_o)),
            Tag::Band(k) => Some(([0.0, 0.0], self.bands[k])),
            Tag::Hole(j) => Some((self.holes[j].c, self.holes[j].r)),
            Tag::Cut0 | Tag::Cut1 => None,
        }
    }

    /// The point of curve `tag` halfway between its points `a` and `b` (arc midpoint for
    /// arcs shorter than a half circle, chord midpoint for lines).
    pub fn curve_mid(&self, tag: Tag, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        let m = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        match self.arc(tag) {
            None => m,
            Some((c, r)) => {
                let v = [m[0] - c[0], m[1] - c[1]];
                let n = v[0].hypot(v[1]);
                [c[0] + r * v[0] / n, c[1] + r * v[1] / n]
            }
        }
    }

    /// Largest chord of curve `tag` whose sagitta is within the chord tolerance.
    pub fn chord_limit(&self, tag: Tag) -> f64 {
        match self.arc(tag) {
            None => f64::INFINITY,
            Some((_, r)) => {
                let phi = if self.tol < r {
                    2.0 * (1.0 - self.tol / r).acos()
                } else {
                    PI
                };
                2.0 * r * (0.5 * phi.min(PI / 3.0)).sin()
            }
        }
    }
}

enum Geom {
    Arc {
        c: [f64; 2],
        r: f64,
        a0: f64,
        a1: f64,
    },
    Line {
        p0: [f64; 2],
        p1: [f64; 2],
    },
}

impl Geom {
    fn at(&self, t: f64) -> [f64; 2] {
        match *self {
            Geom::Arc { c, r, a0, a1 } => {
                let p = polar(r, a0 + t * (a1 - a0));
                [c[0] + p[0], c[1] + p[1]]
            }
            Geom::Line { p0, p1 } => [p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])],
        }
    }
    fn length(&self) -> f64 {
        match *self {
            Geom::Arc { r, a0, a1, .. } => r * (a1 - a0).abs(),
            Geom::Line { p0, p1 } => dist(p0, p1),
        }
    }
}

/// Discretised boundary and interior curves: points, their kinds, and the constraint
/// segments `(a, b, tag)`.
#[derive(Default)]
pub struct Boundary {
    pub pts: Vec<[f64; 2]>,
    pub kinds: Vec<VKind>,
    pub segs: Vec<(usize, usize, Tag)>,
}

impl Boundary {
    fn vertex(&mut self, p: [f64; 2], kind: VKind) -> usize {
        self.pts.push(p);
        self.kinds.push(kind);
        self.pts.len() - 1
    }

    /// Divide one piece from vertex `v0` to `v1` (equal for a closed circle).
    fn piece(&mut self, dom: &Domain, geom: Geom, tag: Tag, v0: usize, v1: usize) {
        let len = geom.length();
        let cmax = dom.chord_limit(tag);
        let h_lo = dom.size * dom.ratio * TRI_SCALE;
        let m = ((4.0 * len / h_lo.min(cmax)).ceil() as usize).clamp(32, 20_000);
        let dens = |t: f64| 1.0 / dom.h_tri(geom.at(t)).min(cmax);
        let mut cum = vec![0.0; m + 1];
        let mut prev = dens(0.0);
        for k in 1..=m {
            let d = dens(k as f64 / m as f64);
            cum[k] = cum[k - 1] + 0.5 * (prev + d) * len / m as f64;
            prev = d;
        }
        let total = cum[m];
        let closed = v0 == v1;
        let min_n = if closed { 6 } else { 1 };
        let n = ((total - 1e-9).ceil() as usize).max(min_n);
        let mut last = v0;
        let mut k = 0;
        for i in 1..n {
            let target = total * i as f64 / n as f64;
            while k < m && cum[k + 1] < target {
                k += 1;
            }
            let span = cum[k + 1] - cum[k];
            let f = if span > 0.0 {
                (target - cum[k]) / span
            } else {
                0.5
            };
            let t = (k as f64 + f) / m as f64;
            let v = self.vertex(geom.at(t), VKind::Curve(tag));
            self.segs.push((last, v, tag));
            last = v;
        }
        self.segs.push((last, v1, tag));
    }
}

/// Sorted, disjoint θ-intervals (in [0, 2π) unless the sector is partial) where the circle
/// ρ = `rho` runs inside a hole, with the hole index.
fn band_hole_intervals(dom: &Domain, rho: f64) -> Vec<(f64, f64, usize)> {
    let mut iv = Vec::new();
    for (j, h) in dom.holes.iter().enumerate() {
        let d = h.c[0].hypot(h.c[1]);
        if (rho - d).abs() < h.r {
            let cos = ((rho * rho + d * d - h.r * h.r) / (2.0 * rho * d)).clamp(-1.0, 1.0);
            let delta = cos.acos();
            let phi = h.c[1].atan2(h.c[0]);
            let phi = if phi < 0.0 { phi + TAU } else { phi };
            iv.push((phi - delta, phi + delta, j));
        }
    }
    iv.sort_by(|a, b| a.0.total_cmp(&b.0));
    iv
}

/// Discretise every curve of the domain.
pub fn discretise(dom: &Domain) -> Boundary {
    let mut b = Boundary::default();
    // Breakpoints on each hole wall: (angle seen from the hole centre, vertex).
    let mut hole_breaks: Vec<Vec<(f64, usize)>> = vec![Vec::new(); dom.holes.len()];
    if dom.full {
        full_rims(dom, &mut b);
        for (k, &rho) in dom.bands.iter().enumerate() {
            band_arcs(dom, &mut b, &mut hole_breaks, k, rho, None);
        }
    } else {
        sector_outline(dom, &mut b, &mut hole_breaks);
    }
    for (j, breaks) in hole_breaks.iter_mut().enumerate() {
        hole_wall(dom, &mut b, j, std::mem::take(breaks));
    }
    b
}

/// Full disc: the inner and outer rims as closed circles, each from one vertex at θ = 0.
fn full_rims(dom: &Domain, b: &mut Boundary) {
    for (tag, r) in [(Tag::InnerRim, dom.r_i), (Tag::OuterRim, dom.r_o)] {
        let v = b.vertex(polar(r, 0.0), VKind::Curve(tag));
        let geom = Geom::Arc {
            c: [0.0, 0.0],
            r,
            a0: 0.0,
            a1: TAU,
        };
        b.piece(dom, geom, tag, v, v);
    }
}

/// Sector: the two cut lines (split at the band radii), the rim arcs between them, and
/// the band arcs, which start and end on the cut lines.
fn sector_outline(dom: &Domain, b: &mut Boundary, hole_breaks: &mut [Vec<(f64, usize)>]) {
    let o = [0.0, 0.0];
    let mut radii = vec![dom.r_i];
    radii.extend(&dom.bands);
    radii.push(dom.r_o);
    let mut line_vertices = Vec::new();
    for (tag, theta) in [(Tag::Cut0, 0.0), (Tag::Cut1, dom.angle)] {
        let vs: Vec<usize> = radii
            .iter()
            .map(|&r| b.vertex(polar(r, theta), VKind::Corner))
            .collect();
        for (w, r) in vs.windows(2).zip(radii.windows(2)) {
            let geom = Geom::Line {
                p0: polar(r[0], theta),
                p1: polar(r[1], theta),
            };
            b.piece(dom, geom, tag, w[0], w[1]);
        }
        line_vertices.push(vs);
    }
    let last = radii.len() - 1;
    for (tag, k) in [(Tag::InnerRim, 0), (Tag::OuterRim, last)] {
        let geom = Geom::Arc {
            c: o,
            r: radii[k],
            a0: 0.0,
            a1: dom.angle,
        };
        b.piece(dom, geom, tag, line_vertices[0][k], line_vertices[1][k]);
    }
    for (k, &rho) in dom.bands.iter().enumerate() {
        band_arcs(
            dom,
            b,
            hole_breaks,
            k,
            rho,
            Some((line_vertices[0][k + 1], line_vertices[1][k + 1])),
        );
    }
}

/// The wall of hole `j`: a closed circle if nothing crosses it, otherwise arcs between
/// its breakpoints in order of angle about the hole centre.
fn hole_wall(dom: &Domain, b: &mut Boundary, j: usize, mut br: Vec<(f64, usize)>) {
    let h = &dom.holes[j];
    let tag = Tag::Hole(j);
    if br.is_empty() {
        let v = b.vertex([h.c[0] + h.r, h.c[1]], VKind::Curve(tag));
        let geom = Geom::Arc {
            c: h.c,
            r: h.r,
            a0: 0.0,
            a1: TAU,
        };
        b.piece(dom, geom, tag, v, v);
        return;
    }
    br.sort_by(|a, b| a.0.total_cmp(&b.0));
    for i in 0..br.len() {
        let (a0, v0) = br[i];
        let (mut a1, v1) = br[(i + 1) % br.len()];
        if a1 <= a0 {
            a1 += TAU;
        }
        let geom = Geom::Arc {
            c: h.c,
            r: h.r,
            a0,
            a1,
        };
        b.piece(dom, geom, tag, v0, v1);
    }
}

/// Pieces of band circle k outside the holes; `ends` are the cut-line vertices of a
/// partial sector (None: a full circle).
fn band_arcs(
    dom: &Domain,
    b: &mut Boundary,
    hole_breaks: &mut [Vec<(f64, usize)>],
    k: usize,
    rho: f64,
    ends: Option<(usize, usize)>,
) {
    let tag = Tag::Band(k);
    let o = [0.0, 0.0];
    let iv = band_hole_intervals(dom, rho);
    // Interval end vertices, registered on the hole wall too.
    let mut marks = Vec::new();
    for &(t0, t1, j) in &iv {
        let mut pair = [0; 2];
        for (slot, t) in pair.iter_mut().zip([t0, t1]) {
            let p = polar(rho, t);
            let v = b.vertex(p, VKind::Corner);
            let h = dom.holes[j];
            let ang = (p[1] - h.c[1]).atan2(p[0] - h.c[0]);
            hole_breaks[j].push((if ang < 0.0 { ang + TAU } else { ang }, v));
            *slot = v;
        }
        marks.push((t0, t1, pair));
    }
    let arc = |a0: f64, a1: f64| Geom::Arc {
        c: o,
        r: rho,
        a0,
        a1,
    };
    match ends {
        Some((v_start, v_end)) => {
            let (mut t, mut v) = (0.0, v_start);
            for &(t0, t1, [w0, w1]) in &marks {
                b.piece(dom, arc(t, t0), tag, v, w0);
                t = t1;
                v = w1;
            }
            b.piece(dom, arc(t, dom.angle), tag, v, v_end);
        }
        None if marks.is_empty() => {
            let v = b.vertex(polar(rho, 0.0), VKind::Curve(tag));
            b.piece(dom, arc(0.0, TAU), tag, v, v);
        }
        None => {
            for i in 0..marks.len() {
                let (_, t1, [_, w1]) = marks[i];
                let (mut t0n, _, [w0n, _]) = marks[(i + 1) % marks.len()];
                if t0n <= t1 {
                    t0n += TAU;
                }
                b.piece(dom, arc(t1, t0n), tag, w1, w0n);
            }
        }
    }
}
