//! Braking load → heat flux on the friction face (docs/physics.md#braking-load; source eqs. 6.15–6.23).
//!
//! Vehicle model (`[load] model = "vehicle"`):
//!
//! ```text
//!     a    = g c μ / (1 + d μ)            rear-wheel-only deceleration (or given)
//!            c = static rear load fraction, d = h / l (CG height / wheelbase)
//!     t_s  = V₁ / a                       stopping time
//!     K1   = 1 + I_w / (m R²)             rotating-mass factor, I_w = m_w R² (or given)
//!     P(t) = K1 m a (V₁ − a t)            braking power, 0 ≤ t ≤ t_s
//!     q(t) = σ P(t) / (n_f A_p)           flux into ONE friction face, n_f = 2 faces
//!     A_p  = 2π r_e w                     swept (pad-band) area of one face
//! ```
//!
//! Flux model (`model = "flux"`): q(t) = q₀ (1 − t/t_d) for t ≤ t_d, or a piecewise-linear
//! time table; uniform over the pad band.
//!
//! Pressure model (`model = "pressure"`, uniform contact pressure):
//!
//! ```text
//!     q(r, t) = σ f p ω(t) r (θ_p / 360°),   ω(t) = ω₀ (1 − t/t_s)
//! ```
//!
//! The flux is separable, q(x, t) = q̂(x) g(t); the solver takes q̂ on the pad band and g.

use serde::Serialize;
use std::sync::Arc;

/// Every derived load quantity, printed and stored in `summary.json` under `load`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LoadSummary {
    pub model: String,
    /// vehicle mass m, kg
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// initial speed V₁, m/s
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// deceleration a, m/s²
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deceleration: Option<f64>,
    /// rotating-mass factor K1
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k1: Option<f64>,
    /// stopping time t_s (end of the flux), s
    pub stop_time: f64,
    /// heat partition factor σ
    pub partition: f64,
    /// swept area of one face A_p, m²
    pub swept_area: f64,
    /// number of friction faces sharing the heat
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faces: Option<f64>,
    /// flux at t = 0 (at the effective radius for the pressure model), W/m²
    pub q0: f64,
    /// braking power at t = 0, W (vehicle model)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power0: Option<f64>,
    /// total heat into one face over the stop, ∫∫ q dA dt, J (exact integral of the model)
    pub total_heat_face: f64,
    /// vehicle kinetic energy incl. rotating masses ½ K1 m V₁², J (vehicle model)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kinetic_energy: Option<f64>,
    /// braking distance V₁²/(2a), m (vehicle model)
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopping_distance: Option<f64>,
}

/// The time shape of the flux, g(t) with g(0) = 1 for the decaying models.
#[derive(Clone, Debug, PartialEq)]
pub enum TimeShape {
    /// 1 − t/t_s for 0 ≤ t ≤ t_s, 0 after.
    LinearDecay { stop: f64 },
    /// Piecewise-linear (t, value) table, 0 outside it; values are absolute (q̂ = 1).
    /// Two rows at one time are a step: at that instant the value is the earlier row's
    /// (left-continuous), so an implicit step ending there (sampled at its end) still
    /// sees the value before the jump and the next step the value after it.
    Table(Vec<(f64, f64)>),
}

impl TimeShape {
    pub fn eval(&self, t: f64) -> f64 {
        match self {
            TimeShape::LinearDecay { stop } => {
                if (0.0..=*stop).contains(&t) {
                    1.0 - t / stop
                } else {
                    0.0
                }
            }
            TimeShape::Table(pts) => table_eval(pts, t),
        }
    }
    /// ∫₀^∞ g dt, exact.
    pub fn integral(&self) -> f64 {
        match self {
            TimeShape::LinearDecay { stop } => 0.5 * stop,
            TimeShape::Table(pts) => pts
                .windows(2)
                .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
                .sum(),
        }
    }
    /// ∫₀^end g dt, exact.
    pub fn integral_to(&self, end: f64) -> f64 {
        match self {
            TimeShape::LinearDecay { stop } => {
                let t = end.clamp(0.0, *stop);
                t - t * t / (2.0 * stop)
            }
            TimeShape::Table(pts) => pts
                .windows(2)
                .map(|w| {
                    let (a, b) = (w[0], w[1]);
                    if end <= a.0 {
                        0.0
                    } else if end >= b.0 {
                        0.5 * (a.1 + b.1) * (b.0 - a.0)
                    } else {
                        // a.0 < end < b.0, so b.0 > a.0 (a step is never cut)
                        let v = a.1 + (b.1 - a.1) * (end - a.0) / (b.0 - a.0);
                        0.5 * (a.1 + v) * (end - a.0)
                    }
                })
                .sum(),
        }
    }
    /// The time at which the flux ends.
    pub fn end(&self) -> f64 {
        match self {
            TimeShape::LinearDecay { stop } => *stop,
            TimeShape::Table(pts) => pts.last().map(|p| p.0).unwrap_or(0.0),
        }
    }
    pub fn to_fn(&self) -> solver::heat::TimeFn {
        let s = self.clone();
        Arc::new(move |t| s.eval(t))
    }
}

fn table_eval(pts: &[(f64, f64)], t: f64) -> f64 {
    match pts.iter().position(|p| p.0 >= t) {
        None => 0.0,
        Some(0) if t == pts[0].0 => pts[0].1,
        Some(0) => 0.0,
        Some(i) => {
            let (a, b) = (pts[i - 1], pts[i]);
            a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
        }
    }
}

/// Spatial distribution of the flux on the pad band.
#[derive(Clone, Debug, PartialEq)]
pub enum SpaceShape {
    /// q̂(x) = q₀
    Uniform { q0: f64 },
    /// q̂(x) = slope · r (pressure model)
    Radial { slope: f64 },
}

impl SpaceShape {
    /// ∫ q̂ over the annular band [r1, r2] of a sector of `angle` radians, exact:
    /// uniform q₀·(angle/2)(r2² − r1²), radial slope·(angle/3)(r2³ − r1³).
    pub fn band_integral(&self, r1: f64, r2: f64, angle: f64) -> f64 {
        match self {
            SpaceShape::Uniform { q0 } => q0 * 0.5 * angle * (r2 * r2 - r1 * r1),
            SpaceShape::Radial { slope } => slope * angle * (r2.powi(3) - r1.powi(3)) / 3.0,
        }
    }
    /// q̂ at radius r.
    pub fn eval(&self, r: f64) -> f64 {
        match self {
            SpaceShape::Uniform { q0 } => *q0,
            SpaceShape::Radial { slope } => slope * r,
        }
    }
}

/// A resolved flux load: q(r, t) = space(r)·time(t), plus its summary.
#[derive(Clone, Debug, PartialEq)]
pub struct FluxLoad {
    pub space: SpaceShape,
    pub time: TimeShape,
    pub summary: LoadSummary,
}

/// Rear-wheel-limited deceleration a = g c μ/(1 + d μ), d = h/l.
pub fn rear_wheel_deceleration(
    gravity: f64,
    rear_fraction: f64,
    cg_height: f64,
    wheelbase: f64,
    friction: f64,
) -> f64 {
    let d = cg_height / wheelbase;
    gravity * rear_fraction * friction / (1.0 + d * friction)
}

/// K1 = 1 + I_w/(m R²).
pub fn rotating_mass_factor(wheel_inertia: f64, mass: f64, rolling_radius: f64) -> f64 {
    1.0 + wheel_inertia / (mass * rolling_radius * rolling_radius)
}

/// Inputs of the vehicle model, all resolved to numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    pub mass: f64,
    pub speed: f64,
    pub deceleration: f64,
    pub k1: f64,
    pub partition: f64,
    pub swept_area: f64,
    pub faces: f64,
}

impl Vehicle {
    /// The flux load of the vehicle model (docs/physics.md#braking-load).
    pub fn flux(&self) -> FluxLoad {
        let ts = self.speed / self.deceleration;
        let p0 = self.k1 * self.mass * self.deceleration * self.speed;
        let q0 = self.partition * p0 / (self.faces * self.swept_area);
        let ke = 0.5 * self.k1 * self.mass * self.speed * self.speed;
        FluxLoad {
            space: SpaceShape::Uniform { q0 },
            time: TimeShape::LinearDecay { stop: ts },
            summary: LoadSummary {
                model: "vehicle".into(),
                mass: Some(self.mass),
                speed: Some(self.speed),
                deceleration: Some(self.deceleration),
                k1: Some(self.k1),
                stop_time: ts,
                partition: self.partition,
                swept_area: self.swept_area,
                faces: Some(self.faces),
                q0,
                power0: Some(p0),
                total_heat_face: q0 * self.swept_area * 0.5 * ts,
                kinetic_energy: Some(ke),
                stopping_distance: Some(self.speed * self.speed / (2.0 * self.deceleration)),
            },
        }
    }
}

/// The seed's own energy check (docs/physics.md#seed-check): ΔT_avg = ½(½ K1 m V₁²)/(ρ_d c_d A_p L_total).
pub fn seed_average_rise(
    k1: f64,
    mass: f64,
    speed: f64,
    density: f64,
    specific_heat: f64,
    swept_area: f64,
    thickness: f64,
) -> f64 {
    let ke_avg = 0.5 * (0.5 * k1 * mass * speed * speed);
    ke_avg / (density * swept_area * thickness * specific_heat)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Worked example of docs/physics.md#braking-load: cast iron, 191 kg, r_e 55 mm, 60 km/h:
    /// a = 3.2502, t_s = 5.128 s, A_p = 8.6394e-3 m², q(0) = 528 117 W/m².
    #[test]
    fn spec_worked_example() {
        let a = rear_wheel_deceleration(9.81, 0.6283, 0.62218, 1.33, 0.7);
        assert!((a - 3.2502).abs() < 1e-4, "{a}");
        let k1 = rotating_mass_factor(12.0 * 0.3 * 0.3, 191.0, 0.3);
        assert!((k1 - 1.0628).abs() < 1e-4);
        let ci = materials::library("cast_iron").unwrap();
        let pad = materials::library("pad").unwrap();
        let v = Vehicle {
            mass: 191.0,
            speed: 60.0 / 3.6,
            deceleration: a,
            k1,
            partition: materials::partition_factor(&ci, &pad),
            swept_area: 2.0 * PI * 0.055 * 0.025,
            faces: 2.0,
        };
        let f = v.flux();
        assert!((f.summary.stop_time - 5.128).abs() < 1e-3);
        assert!((f.summary.swept_area - 8.6394e-3).abs() < 1e-7);
        assert!(
            (f.summary.q0 - 528_117.0).abs() / 528_117.0 < 1e-4,
            "{}",
            f.summary.q0
        );
        // total heat of one face = σ K E / 2
        let expect = 0.5 * v.partition * 0.5 * k1 * 191.0 * v.speed * v.speed;
        assert!((f.summary.total_heat_face - expect).abs() / expect < 1e-12);
        // laden deceleration 3.6961 (docs/physics.md#braking-load), 40 km/h stop in 3.42 s for the unladen bike
        let al = rear_wheel_deceleration(9.81, 0.7145, 0.62218, 1.33, 0.7);
        assert!((al - 3.6961).abs() < 2e-4, "{al}");
        assert!(((40.0 / 3.6) / a - 3.42).abs() < 5e-3);
    }

    /// docs/physics.md#seed-check: cast iron, 191 kg, r = 110 mm, 40 km/h, K1 = 1.1 → 20.65 K.
    #[test]
    fn seed_average_rise_reproduces_the_surviving_row() {
        let dt = seed_average_rise(
            1.1,
            191.0,
            40.0 / 3.6,
            7228.0,
            419.0,
            2.0 * PI * 0.110 * 0.025,
            0.006,
        );
        assert!((dt - 20.65).abs() < 0.01, "{dt}");
    }

    #[test]
    fn time_shapes() {
        let d = TimeShape::LinearDecay { stop: 4.0 };
        assert_eq!(d.eval(0.0), 1.0);
        assert_eq!(d.eval(2.0), 0.5);
        assert_eq!(d.eval(5.0), 0.0);
        assert_eq!(d.integral(), 2.0);
        let t = TimeShape::Table(vec![(0.0, 10.0), (1.0, 20.0), (3.0, 0.0)]);
        assert_eq!(t.eval(0.5), 15.0);
        assert_eq!(t.eval(2.0), 10.0);
        assert_eq!(t.eval(3.5), 0.0);
        assert_eq!(t.integral(), 15.0 + 20.0);
        assert_eq!(t.integral_to(1.0), 15.0);
        assert_eq!(t.integral_to(2.0), 15.0 + 15.0);
        assert_eq!(t.integral_to(9.0), t.integral());
        assert_eq!(d.integral_to(2.0), 2.0 - 0.5);
        // a step at t = 1: 10 on [0, 1], 4 on [1, 2]
        let s = TimeShape::Table(vec![(0.0, 10.0), (1.0, 10.0), (1.0, 4.0), (2.0, 4.0)]);
        assert_eq!(s.eval(1.0), 10.0);
        assert_eq!(s.eval(1.0 + 1e-12), 4.0);
        assert_eq!(s.eval(0.999), 10.0);
        assert_eq!(s.integral(), 14.0);
        assert_eq!(s.integral_to(1.0), 10.0);
        assert_eq!(s.integral_to(1.5), 12.0);
        assert_eq!(d.integral_to(10.0), d.integral());
    }
}
