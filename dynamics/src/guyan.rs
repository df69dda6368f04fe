//! Guyan (static) condensation to master DOFs and expansion back.
//!
//! Split the DOFs into masters m and slaves s. Slaves follow the masters statically,
//! `K_ss u_s + K_sm u_m = 0`, so
//!
//! ```text
//! u = T u_m,   T = [I; −K_ss⁻¹ K_sm]   (rows in the original DOF order)
//! K_r = Tᵀ K T,  M_r = Tᵀ M T,  C_r = Tᵀ C T,  f_r = Tᵀ f
//! ```
//!
//! K_r is exact for static loads on the masters; M_r and C_r are exact when the slaves
//! carry no mass (and no damping), which is the case of the seed's motorcycle frame.
//! This is ANSYS's reduced transient (`TRNOPT,REDUC` with `M` master DOFs).

use super::dense::DenseSpd;
use super::{DynError, Mat, Vector};

#[derive(Clone, Debug)]
pub struct Guyan {
    masters: Vec<usize>,
    /// n × n_m transformation T.
    t: Mat,
}

impl Guyan {
    /// Build T for stiffness `k` (n × n, SPD on the slaves) and master indices `masters`.
    /// `label(i)` names DOF i for error messages.
    pub fn new(
        k: &Mat,
        masters: &[usize],
        label: &dyn Fn(usize) -> String,
    ) -> Result<Self, DynError> {
        let n = k.nrows();
        let mut is_master = vec![false; n];
        for &m in masters {
            if m >= n {
                return Err(DynError::BadMaster {
                    dof: format!("free DOF {m}"),
                });
            }
            if is_master[m] {
                return Err(DynError::DuplicateMaster { dof: label(m) });
            }
            is_master[m] = true;
        }
        if masters.is_empty() {
            return Err(DynError::BadMaster {
                dof: "(none given)".into(),
            });
        }
        let slaves: Vec<usize> = (0..n).filter(|&i| !is_master[i]).collect();
        let kss = Mat::from_fn(slaves.len(), slaves.len(), |i, j| k[(slaves[i], slaves[j])]);
        let ksm = Mat::from_fn(slaves.len(), masters.len(), |i, j| {
            k[(slaves[i], masters[j])]
        });
        let mut t = Mat::zeros(n, masters.len());
        for (j, &m) in masters.iter().enumerate() {
            t[(m, j)] = 1.0;
        }
        if !slaves.is_empty() {
            let f = DenseSpd::new(&kss).map_err(|row| DynError::Singular {
                dof: label(slaves[row]),
            })?;
            let x = f.solve_mat(&ksm);
            for (i, &s) in slaves.iter().enumerate() {
                for j in 0..masters.len() {
                    t[(s, j)] = -x[(i, j)];
                }
            }
        }
        Ok(Self {
            masters: masters.to_vec(),
            t,
        })
    }

    pub fn masters(&self) -> &[usize] {
        &self.masters
    }
    pub fn transformation(&self) -> &Mat {
        &self.t
    }
    /// `Tᵀ A T`.
    pub fn reduce(&self, a: &Mat) -> Mat {
        let r = self.t.transpose() * a * &self.t;
        (&r + r.transpose()) * 0.5
    }
    /// `Tᵀ f`.
    pub fn reduce_vec(&self, f: &Vector) -> Vector {
        self.t.tr_mul(f)
    }
    /// `T u_m`.
    pub fn expand(&self, um: &Vector) -> Vector {
        &self.t * um
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two springs in series, mass only at the end: the condensed stiffness is the series
    /// stiffness and the expansion puts the middle node at the static position.
    #[test]
    fn series_springs() {
        let (k1, k2) = (100.0, 300.0);
        let k = Mat::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2]);
        let g = Guyan::new(&k, &[1], &|i| i.to_string()).unwrap();
        let kr = g.reduce(&k);
        assert!((kr[(0, 0)] - k1 * k2 / (k1 + k2)).abs() < 1e-12);
        let u = g.expand(&Vector::from_element(1, 1.0));
        assert!((u[0] - k2 / (k1 + k2)).abs() < 1e-15);
        assert!(matches!(
            Guyan::new(&k, &[1, 1], &|i| i.to_string()),
            Err(DynError::DuplicateMaster { .. })
        ));
        assert!(matches!(
            Guyan::new(&k, &[5], &|i| i.to_string()),
            Err(DynError::BadMaster { .. })
        ));
    }
}
