//! What a run is asked for ([`Options`]: method, tolerances, steps, sampling, the step grid)
//! and what a run into a caller's recorder returns ([`Report`]).

use super::recorder::Sampling;
use super::solution::Status;
use crate::solve::control::StepControl;
use crate::solve::{Method, Stats, Tolerance};

/// Solver options.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Integration method.
    pub method: Method,
    /// Tolerances of adaptive methods.
    pub tol: Tolerance,
    /// Step size of fixed-step methods; initial step of adaptive ones (`None`: automatic).
    pub h: Option<f64>,
    /// Run an adaptive method with the constant step `h`, ignoring its error estimate
    /// (convergence studies, naive-solver demonstrations).
    pub fixed_step: bool,
    /// Largest step [s].
    pub h_max: f64,
    /// Step budget (accepted + rejected).
    pub max_steps: u64,
    /// Wall-clock budget [s] (checked every 1024 steps); `None`: unbounded.
    pub max_wall_s: Option<f64>,
    /// What to push to the recorder.
    pub sampling: Sampling,
    /// Step-size controller of adaptive methods.
    pub step_control: StepControl,
    /// Choose steps adaptively (default), record the step ends, or replay recorded ones.
    pub grid: StepGrid,
}

/// Where the steps come from.
///
/// `Replay` makes a run a smooth function of the system's parameters: an adaptive run's
/// step sequence changes with a parameter in jumps (one more step, one rejection less), so a
/// finite-difference quotient of two adaptive runs carries an error of the order of the
/// integration tolerance divided by the difference step. Replaying the steps of one run for
/// every difference quotient differentiates one fixed discrete scheme instead ("internal
/// numerical differentiation", Bock 1981), which is what the identification's Jacobians do.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum StepGrid {
    /// Step sizes from the error estimate (or `h` for fixed-step runs).
    #[default]
    Adaptive,
    /// Adaptive, and the end of every accepted step (or the event that cut it short) is
    /// returned in [`Report::steps`] / [`Solution::steps`](super::Solution::steps).
    Record,
    /// Step to each listed time after the current one in turn (stop instants and located
    /// events cut a step short as usual; past the list's end, one step to the end), with no
    /// error control: the steps of a recorded run.
    Replay(std::sync::Arc<[f64]>),
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Ros34pw2,
            tol: Tolerance::default(),
            h: None,
            fixed_step: false,
            h_max: f64::INFINITY,
            max_steps: 50_000_000,
            max_wall_s: None,
            sampling: Sampling::EverySteps,
            step_control: StepControl::Integral,
            grid: StepGrid::Adaptive,
        }
    }
}

/// Outcome of a run whose samples went to a caller's recorder.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Step statistics.
    pub stats: Stats,
    /// How the run ended.
    pub status: Status,
    /// Final time reached [s].
    pub t: f64,
    /// Final state.
    pub x: Vec<f64>,
    /// Number of located events.
    pub n_events: u64,
    /// Ends of the accepted steps (with [`StepGrid::Record`]; empty otherwise).
    pub steps: Vec<f64>,
}
