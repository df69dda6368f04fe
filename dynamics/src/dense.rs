//! Dense symmetric positive definite factorisation `A = L Lᵀ` with a pivot test that
//! names the DOF where positive definiteness is lost (a singular stiffness matrix is the
//! most common modelling error: a free rigid-body motion or an unconnected DOF).

use super::{Mat, Vector};

/// Cholesky factor of a dense SPD matrix.
#[derive(Clone, Debug)]
pub struct DenseSpd {
    l: Mat,
}

/// Relative pivot threshold: a pivot below `PIVOT_TOL · max_i |A_ii|` counts as zero.
/// Stiff "rigid" beams next to soft springs make A ill-conditioned (1e8 stiffness ratio is
/// usual), so the threshold sits well below that but far above round-off (1e-16).
pub const PIVOT_TOL: f64 = 1e-13;

impl DenseSpd {
    /// Factorise `a` (only the lower triangle is read). On failure returns the index of
    /// the first row whose pivot is not positive.
    pub fn new(a: &Mat) -> Result<Self, usize> {
        let n = a.nrows();
        assert_eq!(n, a.ncols(), "DenseSpd: matrix must be square");
        let scale = (0..n).map(|i| a[(i, i)].abs()).fold(0.0_f64, f64::max);
        let tol = PIVOT_TOL * scale.max(f64::MIN_POSITIVE);
        let mut l = Mat::zeros(n, n);
        for j in 0..n {
            let mut d = a[(j, j)];
            for k in 0..j {
                d -= l[(j, k)] * l[(j, k)];
            }
            if d.is_nan() || d <= tol {
                return Err(j);
            }
            let d = d.sqrt();
            l[(j, j)] = d;
            for i in j + 1..n {
                let mut s = a[(i, j)];
                for k in 0..j {
                    s -= l[(i, k)] * l[(j, k)];
                }
                l[(i, j)] = s / d;
            }
        }
        Ok(Self { l })
    }

    pub fn dim(&self) -> usize {
        self.l.nrows()
    }

    /// The lower factor L.
    pub fn lower(&self) -> &Mat {
        &self.l
    }

    /// Solve `L y = b` in place.
    #[allow(clippy::needless_range_loop)]
    pub fn forward(&self, b: &mut [f64]) {
        let n = self.dim();
        for i in 0..n {
            let mut s = b[i];
            for k in 0..i {
                s -= self.l[(i, k)] * b[k];
            }
            b[i] = s / self.l[(i, i)];
        }
    }

    /// Solve `Lᵀ x = y` in place.
    #[allow(clippy::needless_range_loop)]
    pub fn backward(&self, b: &mut [f64]) {
        let n = self.dim();
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= self.l[(k, i)] * b[k];
            }
            b[i] = s / self.l[(i, i)];
        }
    }

    /// Solve `A x = b` in place.
    pub fn solve_in_place(&self, b: &mut Vector) {
        let s = b.as_mut_slice();
        self.forward(s);
        self.backward(s);
    }

    pub fn solve(&self, b: &Vector) -> Vector {
        let mut x = b.clone();
        self.solve_in_place(&mut x);
        x
    }

    /// Solve `A X = B` column by column.
    pub fn solve_mat(&self, b: &Mat) -> Mat {
        let mut x = b.clone();
        for mut col in x.column_iter_mut() {
            let s = col.as_mut_slice();
            self.forward(s);
            self.backward(s);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_spd_and_flags_singular_row() {
        let a = Mat::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let f = DenseSpd::new(&a).unwrap();
        let b = Vector::from_vec(vec![1.0, 2.0, 3.0]);
        let x = f.solve(&b);
        assert!((&a * &x - &b).norm() < 1e-14);
        let s = Mat::from_row_slice(3, 3, &[1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(DenseSpd::new(&s).unwrap_err(), 1);
    }
}
