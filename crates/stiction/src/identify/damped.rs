//! The damped Gauss–Newton step of [`super::lm`]: the normal equations at a point over its
//! free coordinates, and the bounded trial point they give for a damping λ.

use nalgebra::{DMatrix, DVector};

/// The normal equations `JᵀJ δ = −Jᵀr` at a point `q`, over its free coordinates: a coordinate
/// on a bound whose gradient pushes it outwards is held.
pub(super) struct Normal {
    free: Vec<usize>,
    /// `JᵀJ` over the free coordinates.
    a: DMatrix<f64>,
    /// `Jᵀr` over them.
    g: DVector<f64>,
}

impl Normal {
    /// The equations of Jacobian `jac` (in internal coordinates) and residuals `r` at `q`.
    pub fn new(jac: &DMatrix<f64>, r: &[f64], q: &[f64], bounds: &[(f64, f64)]) -> Self {
        let g = jac.transpose() * DVector::from_column_slice(r);
        let free: Vec<usize> = (0..q.len())
            .filter(|&i| !((q[i] <= bounds[i].0 && g[i] > 0.0) || (q[i] >= bounds[i].1 && g[i] < 0.0)))
            .collect();
        let jf = jac.select_columns(&free);
        let a = jf.transpose() * &jf;
        let g = DVector::from_iterator(free.len(), free.iter().map(|&i| g[i]));
        Normal { free, a, g }
    }

    /// No coordinate is free, or the gradient vanishes on all free ones.
    pub fn stationary(&self) -> bool {
        self.g.iter().all(|g| g.abs() <= 1e-300)
    }

    /// The trial point for damping λ (Marquardt's scaling): `(JᵀJ + λ diag JᵀJ) δ = −Jᵀr`,
    /// shrunk as a whole (keeping its direction) until no coordinate `i` moves more than
    /// `bound(i)`, then clipped into the bounds. Returns the trial point and the step taken
    /// over the free coordinates; `None` where the damped matrix is not positive definite.
    pub fn step(
        &self,
        q: &[f64],
        lambda: f64,
        bounds: &[(f64, f64)],
        bound: impl Fn(usize) -> f64,
    ) -> Option<(Vec<f64>, DVector<f64>)> {
        let dmax = self.a.diagonal().max().max(f64::MIN_POSITIVE);
        let mut m = self.a.clone();
        for k in 0..self.free.len() {
            m[(k, k)] += lambda * self.a[(k, k)].max(1e-12 * dmax);
        }
        let mut delta = m.cholesky()?.solve(&(-&self.g));
        let shrink = self
            .free
            .iter()
            .enumerate()
            .map(|(k, &i)| (bound(i) / delta[k].abs()).min(1.0))
            .fold(1.0, f64::min);
        delta *= shrink;
        let mut qt = q.to_vec();
        for (k, &i) in self.free.iter().enumerate() {
            qt[i] = (qt[i] + delta[k]).clamp(bounds[i].0, bounds[i].1);
        }
        let d = DVector::from_iterator(self.free.len(), self.free.iter().map(|&i| qt[i] - q[i]));
        Some((qt, d))
    }

    /// The decrease of the cost `½ Σ r²` that the linear model predicts for the step `d`.
    pub fn predicted(&self, d: &DVector<f64>) -> f64 {
        -(d.dot(&self.g)) - 0.5 * d.dot(&(&self.a * d))
    }
}
