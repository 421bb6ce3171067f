//! Prescribed-motion mode: the measured velocity drives the contact (the kinematic plant,
//! [`KinematicDrive`]) through the exact simulator, and the model's friction force is
//! compared with the measured one at the sample times.
//!
//! The velocity is the measured (or differentiated) one, linear between samples, so the
//! position is the integral of that piecewise-linear velocity from the measured start
//! position. The run starts `warmup` seconds before the window with the internal states at
//! zero and only the window is compared.

use super::free::with_free;
use super::lm::{Gridded, Problem};
use crate::model::input::Input;
use crate::model::kinematic::KinematicDrive;
use crate::sim::{Options, Sampling, Simulator, StepGrid};
use crate::solve::Tolerance;
use crate::FrictionModel;
use std::sync::Arc;

/// Step budget per compared sample of one evaluation during the fit (the final prediction
/// of the report gets [`REPORT_STEPS_PER_SAMPLE`]).
pub const STEPS_PER_SAMPLE: u64 = 30;
/// Step budget per sample of the reported prediction.
pub const REPORT_STEPS_PER_SAMPLE: u64 = 2_000;

/// Residuals `F_model(t_i; p) − F_i` under the measured motion.
pub struct PrescribedProblem {
    /// The model whose values the free parameters replace.
    pub base: Box<dyn FrictionModel>,
    /// Its full parameter vector.
    pub values: Vec<f64>,
    /// Indices of the free parameters in it.
    pub index: Vec<usize>,
    /// The prescribed velocity, `(t, v)` from the run's start on.
    pub velocity: Arc<Input>,
    /// Start time and position of the run.
    pub t0: f64,
    /// Position at `t0` [m].
    pub x0: f64,
    /// The compared sample times.
    pub times: Arc<[f64]>,
    /// The measured force at them [N].
    pub f: Vec<f64>,
    /// Relative tolerance of the integration.
    pub rtol: f64,
    /// Step budget per sample (beyond it the evaluation fails).
    pub steps_per_sample: u64,
}

impl Problem for PrescribedProblem {
    fn measured(&self) -> &[f64] {
        &self.f
    }
    fn predict(&self, p: &[f64]) -> Result<Vec<f64>, String> {
        Ok(self.predict_grid(p, &StepGrid::Adaptive)?.y)
    }
    fn replays(&self) -> bool {
        true
    }
    fn predict_grid(&self, p: &[f64], grid: &StepGrid) -> Result<Gridded, String> {
        let m = with_free(self.base.as_ref(), &self.values, &self.index, p)?;
        let nz = m.n_states();
        let mut sys = KinematicDrive::new(m, (*self.velocity).clone());
        let opts = Options {
            tol: Tolerance { rtol: self.rtol, atol: self.rtol * 1e-6 },
            sampling: Sampling::At(self.times.clone()),
            // a trial point far off (a stiffness 1e4 times too high) must not grind on for
            // minutes: beyond this budget it is a failed, rejected evaluation
            max_steps: self.steps_per_sample * self.times.len() as u64 + 10_000,
            grid: grid.clone(),
            ..Options::default()
        };
        let mut x0 = vec![self.x0];
        x0.extend(std::iter::repeat_n(0.0, nz));
        let t_end = *self.times.last().unwrap_or(&self.t0);
        let sol = Simulator::new(opts).run(&mut sys, self.t0, &x0, t_end);
        if !sol.status.is_success() {
            return Err(format!("the run ended with status {}", sol.status.name()));
        }
        let f = sol.column("friction").ok_or("no friction column")?;
        if f.len() != self.times.len() {
            return Err(format!("{} of {} samples recorded", f.len(), self.times.len()));
        }
        Ok(Gridded { y: f.to_vec(), steps: sol.steps, over_tolerance: sol.stats.over_tolerance })
    }
}
