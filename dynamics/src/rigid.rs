//! Bounce–pitch model: a rigid body (mass m, pitch inertia I about its centre of mass G)
//! on point supports, each a spring k_i and damper c_i (times `count` n_i, e.g. two wheels
//! per axle) at signed horizontal position x_i from G.
//!
//! Coordinates q = (y, θ): y vertical displacement of G (m, up positive), θ pitch angle
//! (rad, positive when a support at x > 0 rises, i.e. counter-clockwise with x to the
//! right — the ROTZ of a frame model). Small angles: support point displacement
//! `w_i = y + x_i θ`. Road height z_i(t) under support i acts through the spring only
//! (the seed's road curb: F_y = (K_f + K_r) R_h).
//!
//! ```text
//! F_i = −n_i [k_i (w_i − z_i) + c_i ẇ_i]             upward support force on the body
//! m ÿ = Σ F_i + F_y − m g,      I θ̈ = Σ x_i F_i + M_z
//! ⇒  M = diag(m, I),  K = Σ n_i k_i [1 x_i; x_i x_i²],  C = Σ n_i c_i [1 x_i; x_i x_i²]
//!    f = (F_y − m g, M_z) + Σ n_i k_i z_i (1, x_i)
//! ```
//!
//! With a front support at x = −L_f and a rear one at x = +L_r these are the seed's
//! eqs. 6.1–6.11 and the Simulink half-car model (whose "−L_f" is this signed x).

use super::{DynError, Mat, Vector};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Support {
    /// Signed horizontal position from G (m).
    pub x: f64,
    /// Spring stiffness per unit (N/m).
    pub stiffness: f64,
    /// Damping per unit (N s/m).
    pub damping: f64,
    /// Number of identical units side by side (wheels per axle).
    pub count: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct RigidBody {
    pub mass: f64,
    pub inertia: f64,
    pub supports: Vec<Support>,
}

impl RigidBody {
    /// Validate: m, I, k > 0, c ≥ 0, count ≥ 1, and at least two supports at distinct x
    /// (otherwise pitch has no stiffness).
    pub fn new(mass: f64, inertia: f64, supports: Vec<Support>) -> Result<Self, DynError> {
        let pos = |what: String, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(DynError::BadValue {
                    what,
                    value: v,
                    rule: "finite and > 0",
                })
            }
        };
        pos("body mass".into(), mass)?;
        pos("body inertia".into(), inertia)?;
        for (i, s) in supports.iter().enumerate() {
            pos(format!("support {} stiffness", i + 1), s.stiffness)?;
            if !(s.damping.is_finite() && s.damping >= 0.0) {
                return Err(DynError::BadValue {
                    what: format!("support {} damping", i + 1),
                    value: s.damping,
                    rule: "finite and >= 0",
                });
            }
            if !(s.count.is_finite() && s.count >= 1.0) {
                return Err(DynError::BadValue {
                    what: format!("support {} count", i + 1),
                    value: s.count,
                    rule: ">= 1",
                });
            }
            if !s.x.is_finite() {
                return Err(DynError::BadValue {
                    what: format!("support {} x", i + 1),
                    value: s.x,
                    rule: "finite",
                });
            }
        }
        let spread = supports
            .iter()
            .map(|s| s.x)
            .fold(f64::NEG_INFINITY, f64::max)
            - supports.iter().map(|s| s.x).fold(f64::INFINITY, f64::min);
        if supports.len() < 2 || spread.is_nan() || spread <= 0.0 {
            return Err(DynError::Singular {
                dof: "pitch θ (the body needs supports at two different x)".into(),
            });
        }
        Ok(Self {
            mass,
            inertia,
            supports,
        })
    }

    /// `(M, C, K)`, 2 × 2 in the order (y, θ).
    pub fn matrices(&self) -> (Mat, Mat, Mat) {
        let m = Mat::from_row_slice(2, 2, &[self.mass, 0.0, 0.0, self.inertia]);
        let mut k = Mat::zeros(2, 2);
        let mut c = Mat::zeros(2, 2);
        for s in &self.supports {
            let b = [1.0, s.x];
            for i in 0..2 {
                for j in 0..2 {
                    k[(i, j)] += s.count * s.stiffness * b[i] * b[j];
                    c[(i, j)] += s.count * s.damping * b[i] * b[j];
                }
            }
        }
        (m, c, k)
    }

    /// Load vector f for vertical force F_y (N), pitch moment M_z (N m), road heights
    /// `road[i]` (m) under each support and gravity g (m/s², 0 = off).
    pub fn load(&self, fy: f64, mz: f64, road: &[f64], g: f64) -> Vector {
        let mut f = Vector::from_vec(vec![fy - self.mass * g, mz]);
        for (s, z) in self.supports.iter().zip(road) {
            f[0] += s.count * s.stiffness * z;
            f[1] += s.count * s.stiffness * z * s.x;
        }
        f
    }

    /// Upward force of support i on the body, `F_i = −n_i [k_i (w_i − z_i) + c_i ẇ_i]`.
    pub fn support_force(&self, i: usize, q: &Vector, qd: &Vector, road: f64) -> f64 {
        let s = &self.supports[i];
        let w = q[0] + s.x * q[1];
        let wd = qd[0] + s.x * qd[1];
        -s.count * (s.stiffness * (w - road) + s.damping * wd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balanced_supports_decouple() {
        // k_f L_f = k_r L_r: K is diagonal
        let b = RigidBody::new(
            191.0,
            335.0,
            vec![
                Support {
                    x: -0.8356,
                    stiffness: 6686.0,
                    damping: 319.0,
                    count: 1.0,
                },
                Support {
                    x: 0.8356 * 6686.0 / 11300.0,
                    stiffness: 11300.0,
                    damping: 398.0,
                    count: 1.0,
                },
            ],
        )
        .unwrap();
        let (_, _, k) = b.matrices();
        assert!(k[(0, 1)].abs() < 1e-9 * k[(0, 0)]);
        assert!(RigidBody::new(
            1.0,
            1.0,
            vec![Support {
                x: 0.0,
                stiffness: 1.0,
                damping: 0.0,
                count: 1.0
            }]
        )
        .is_err());
        assert!(RigidBody::new(0.0, 1.0, b.supports.clone()).is_err());
    }
}
