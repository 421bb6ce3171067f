//! What the optimiser minimises and how: a least-squares [`Problem`] (a measurement and a
//! model's prediction of it at natural parameters), its free [`Coordinate`]s and the
//! optimiser's [`Options`]. The optimiser itself is [`super::lm`]; the Jacobian's differences
//! ([`super::differences`]) and the reparameterisations ([`super::reparam`]) use these alone.

use crate::sim::StepGrid;

/// A least-squares problem: a model's prediction of a measurement at natural parameters.
pub trait Problem: Sync {
    /// The measurement the prediction is compared with.
    fn measured(&self) -> &[f64];
    /// The model's prediction at `p`; `Err(reason)` where the model cannot be evaluated there
    /// (a failed simulation, an invalid parameter combination): the optimiser rejects such a
    /// trial point.
    fn predict(&self, p: &[f64]) -> Result<Vec<f64>, String>;
    /// The residuals `prediction − measurement`.
    fn residuals(&self, p: &[f64]) -> Result<Vec<f64>, String> {
        Ok(self.predict(p)?.iter().zip(self.measured()).map(|(m, y)| m - y).collect())
    }
    /// Does the prediction come from a simulation whose steps [`Problem::predict_grid`] can
    /// record and replay? Then the Jacobian differences one fixed discrete scheme (see
    /// [`StepGrid`]) instead of two adaptive runs.
    fn replays(&self) -> bool {
        false
    }
    /// The prediction with the steps chosen as `grid` says.
    fn predict_grid(&self, p: &[f64], grid: &StepGrid) -> Result<Gridded, String> {
        let _ = grid;
        Ok(Gridded { y: self.predict(p)?, steps: Vec::new(), over_tolerance: 0 })
    }
}

/// A prediction on a step grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Gridded {
    /// The prediction (or, inside the optimiser, the residuals).
    pub y: Vec<f64>,
    /// The recorded step ends (empty unless the grid was [`StepGrid::Record`]).
    pub steps: Vec<f64>,
    /// Replayed steps whose error estimate exceeded the tolerance far
    /// ([`Stats::over_tolerance`](crate::solve::Stats::over_tolerance)).
    pub over_tolerance: u64,
}

/// Residuals of a prediction on a step grid.
pub(super) fn residuals_on(problem: &dyn Problem, p: &[f64], grid: &StepGrid) -> Result<Gridded, String> {
    let mut g = problem.predict_grid(p, grid)?;
    for (m, y) in g.y.iter_mut().zip(problem.measured()) {
        *m -= y;
    }
    Ok(g)
}

/// One free parameter as the optimiser sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    /// Lower bound (natural units; may be `-inf`, or `0` for a log parameter).
    pub lo: f64,
    /// Upper bound (may be `inf`).
    pub hi: f64,
    /// Work in `ln p` (parameters spanning decades; keeps them positive).
    pub log: bool,
}

impl Coordinate {
    pub(super) fn to_q(&self, p: f64) -> f64 {
        if self.log {
            p.ln()
        } else {
            p
        }
    }
    pub(super) fn to_p(&self, q: f64) -> f64 {
        if self.log {
            q.exp()
        } else {
            q
        }
    }
    pub(super) fn q_bounds(&self) -> (f64, f64) {
        (self.to_q(self.lo.max(if self.log { 0.0 } else { f64::NEG_INFINITY })), self.to_q(self.hi))
    }
}

/// Difference step of frozen-grid Jacobians ([`Options::frozen`]; internal coordinates:
/// relative for log parameters): truncation ~1e-6 of a column, round-off ~1e-10 of the
/// residuals' scale.
pub const FROZEN_FD_STEP: f64 = 1e-6;

/// Optimiser settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Most iterations (Jacobian evaluations).
    pub max_iter: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction.
    pub ftol: f64,
    /// Stop when the step is below this (relative, internal coordinates).
    pub xtol: f64,
    /// Relative finite-difference step in internal coordinates; keep it well above the
    /// integration tolerance of simulated residuals (about `sqrt(rtol)`).
    pub fd_step: f64,
    /// Largest change of one coordinate per step: `ln` units for log parameters (0.7: a
    /// factor of 2), a fraction of the value for linear ones. A simulated fit has plateaus —
    /// a friction level so high that the mass never slides gives a flat, finite cost — and
    /// an undamped Gauss–Newton step into one never comes back.
    pub max_step: f64,
    /// Central differences (two evaluations per column, error O(h²) instead of O(h): with
    /// `fd_step ≈ rtol^(1/3)` the integration noise weighs `rtol^(1/3)` less than with forward
    /// differences at `sqrt(rtol)`).
    pub central: bool,
    /// Difference quotients on the step grid of the run at the current point (where the
    /// problem [replays](Problem::replays)): the derivative of one discrete scheme, free of
    /// the step-selection noise, so `fd_step` can be small ([`FROZEN_FD_STEP`]).
    pub frozen: bool,
    /// Jump along straight stretches of the path (see `identify::jump`): where the last
    /// accepted steps point one way, try the point further along with its own Jacobian and
    /// one damped step, and keep it if that lowers the cost. Off: plain Levenberg–Marquardt.
    pub jumps: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_iter: 200,
            ftol: 1e-10,
            xtol: 1e-10,
            fd_step: 1e-6,
            max_step: 0.7,
            central: false,
            frozen: false,
            jumps: true,
        }
    }
}

/// Natural parameters from internal coordinates.
pub(super) fn natural(q: &[f64], coords: &[Coordinate]) -> Vec<f64> {
    q.iter().zip(coords).map(|(q, c)| c.to_p(*q)).collect()
}
