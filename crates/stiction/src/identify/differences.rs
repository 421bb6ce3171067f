//! The optimiser's finite-difference Jacobian `∂r/∂q` in internal coordinates, its columns
//! evaluated in parallel (rayon).
//!
//! Forward differences, or central ones with [`Options::central`]. The step is `fd_step` in
//! `ln p` for log coordinates (a relative change of `p`) and `fd_step · max(|q|, scale)` for
//! linear ones. A column whose point fails or leaves the bounds falls back to the other side
//! (one-sided); one that fails both ways is reported as not evaluated.
//!
//! With a step grid (frozen differences, [`Options::frozen`]) every point — the current one
//! included, as the base of one-sided quotients — is simulated on the grid of the current
//! point's adaptive run ([`StepGrid::Replay`]): the quotients differentiate one discrete
//! scheme, a smooth function of the parameters, instead of two adaptive runs whose step
//! sequences differ (an error of order `rtol / fd_step` in every column).

use super::problem::{natural, residuals_on, Coordinate, Options, Problem};
use crate::sim::StepGrid;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::sync::Arc;

/// What a Jacobian is differenced from.
pub(super) struct Differences<'a> {
    pub problem: &'a dyn Problem,
    pub coords: &'a [Coordinate],
    /// Bounds in internal coordinates.
    pub bounds: &'a [(f64, f64)],
    /// Size of each linear coordinate (its start value, its range, or 1).
    pub scale: &'a [f64],
    pub opts: &'a Options,
}

impl Differences<'_> {
    /// The Jacobian at `q` (whose residuals are `r_run`: an adaptive run's, or with
    /// `r_on_grid` already the replay of `grid`), the columns that could not be evaluated,
    /// and the residuals the columns belong to: on `grid` where one is given, else `r_run`.
    pub fn jacobian(
        &self,
        q: &[f64],
        r_run: &[f64],
        grid: Option<&Arc<[f64]>>,
        r_on_grid: bool,
        evaluations: &mut usize,
    ) -> (DMatrix<f64>, Vec<bool>, Vec<f64>) {
        let (problem, coords, bounds, opts) = (self.problem, self.coords, self.bounds, self.opts);
        let replay = grid.map(|g| StepGrid::Replay(g.clone()));
        let residuals = |p: &[f64]| match &replay {
            Some(g) => residuals_on(problem, p, g).map(|run| run.y),
            None => problem.residuals(p),
        };
        // the base of one-sided quotients on the same grid (the adaptive run's residuals
        // differ from it by the integration error), unless `r_run` already is that replay
        let base = replay.as_ref().filter(|_| !r_on_grid).and_then(|_| {
            *evaluations += 1;
            residuals(&natural(q, coords)).ok()
        });
        let r = base.as_deref().unwrap_or(r_run);
        let cols: Vec<(Option<Vec<f64>>, usize)> = (0..q.len())
            .into_par_iter()
            .map(|i| {
                let h = opts.fd_step * if coords[i].log { 1.0 } else { q[i].abs().max(self.scale[i]) };
                let mut used = 0;
                let mut eval = |dir: f64| -> Option<Vec<f64>> {
                    let mut qt = q.to_vec();
                    qt[i] += dir * h;
                    if qt[i] > bounds[i].1 || qt[i] < bounds[i].0 {
                        return None;
                    }
                    used += 1;
                    residuals(&natural(&qt, coords)).ok()
                };
                let plus = eval(1.0);
                let col = match (opts.central, plus) {
                    (true, Some(rp)) => match eval(-1.0) {
                        Some(rm) => Some(rp.iter().zip(&rm).map(|(a, b)| (a - b) / (2.0 * h)).collect()),
                        None => Some(rp.iter().zip(r).map(|(a, b)| (a - b) / h).collect()),
                    },
                    (false, Some(rp)) => Some(rp.iter().zip(r).map(|(a, b)| (a - b) / h).collect()),
                    (_, None) => eval(-1.0).map(|rm| rm.iter().zip(r).map(|(a, b)| (b - a) / h).collect()),
                };
                (col, used)
            })
            .collect();
        let mut j = DMatrix::zeros(r.len(), q.len());
        let mut failed = vec![false; q.len()];
        for (i, (col, used)) in cols.into_iter().enumerate() {
            *evaluations += used;
            match col {
                Some(c) => j.set_column(i, &DVector::from_vec(c)),
                None => failed[i] = true,
            }
        }
        (j, failed, r.to_vec())
    }
}
