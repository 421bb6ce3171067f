//! Simulation mode: a whole experiment (plant, friction, input or controller) is simulated
//! by the exact simulator with the free parameters set by path ([`Experiment::with`]), and
//! one of its columns is compared with the measurement at the sample times.

use super::lm::{Gridded, Problem};
use crate::experiment::Experiment;
use crate::sim::{MemoryRecorder, Sampling, Simulator, StateRecorder, StepGrid};
use std::sync::Arc;

/// Residuals `y_model(t_i; p) − y_i` of one column of a simulated experiment.
pub struct SimulatedProblem {
    /// The experiment with the start values set.
    pub experiment: Experiment,
    /// Paths of the free parameters.
    pub paths: Vec<String>,
    /// The compared column (`x`, `v`, `u`, … as the run names them).
    pub column: String,
    /// The compared sample times.
    pub times: Arc<[f64]>,
    /// The measurement at them.
    pub y: Vec<f64>,
    /// Step budget per sample (beyond it the evaluation fails).
    pub steps_per_sample: u64,
}

/// `e` with the values `p` set at `paths`.
pub fn with_values(e: &Experiment, paths: &[String], p: &[f64]) -> Result<Experiment, String> {
    let mut e = e.clone();
    for (path, v) in paths.iter().zip(p) {
        e.set(path, *v).map_err(|e| e.to_string())?;
    }
    Ok(e)
}

impl SimulatedProblem {
    /// The experiment with the free values set.
    pub fn at(&self, p: &[f64]) -> Result<Experiment, String> {
        with_values(&self.experiment, &self.paths, p)
    }
}

impl Problem for SimulatedProblem {
    fn measured(&self) -> &[f64] {
        &self.y
    }
    fn predict(&self, p: &[f64]) -> Result<Vec<f64>, String> {
        Ok(self.predict_grid(p, &StepGrid::Adaptive)?.y)
    }
    fn replays(&self) -> bool {
        true
    }
    fn predict_grid(&self, p: &[f64], grid: &StepGrid) -> Result<Gridded, String> {
        let run = self.at(p)?.build_selected().map_err(|e| e.to_string())?;
        let mut sc = run.scenario;
        let t_end = *self.times.last().unwrap_or(&sc.t0);
        if self.times[0] < sc.t0 || t_end > sc.t_end {
            return Err(format!(
                "the data window [{}, {t_end}] s lies outside the experiment's [{}, {}] s",
                self.times[0], sc.t0, sc.t_end
            ));
        }
        let mut opts = sc.options.clone();
        opts.sampling = Sampling::At(self.times.clone());
        opts.max_steps = opts.max_steps.min(self.steps_per_sample * self.times.len() as u64 + 10_000);
        opts.grid = grid.clone();
        let sim = Simulator::new(opts);
        // a state is recorded alone, without evaluating the outputs at every sample
        let (y, rep) = match sc.system.state_names().iter().position(|n| *n == self.column) {
            Some(index) => {
                let mut rec = StateRecorder { index, values: Vec::with_capacity(self.times.len()) };
                let rep = sim.run_with(sc.system.as_mut(), sc.t0, &sc.x0, t_end, &mut rec);
                (Some(rec.values), rep)
            }
            None => {
                let mut rec = MemoryRecorder::default();
                let rep = sim.run_with(sc.system.as_mut(), sc.t0, &sc.x0, t_end, &mut rec);
                (rec.sol.column(&self.column).map(<[f64]>::to_vec), rep)
            }
        };
        if !rep.status.is_success() {
            return Err(format!("the run ended with status {}", rep.status.name()));
        }
        let y = y.ok_or_else(|| {
            let names: Vec<String> =
                sc.system.state_names().into_iter().chain(sc.system.output_names()).collect();
            format!("the run has no column `{}`; its columns: {}", self.column, names.join(", "))
        })?;
        if y.len() != self.times.len() {
            return Err(format!("{} of {} samples recorded", y.len(), self.times.len()));
        }
        Ok(Gridded { y, steps: rep.steps, over_tolerance: rep.stats.over_tolerance })
    }
}
