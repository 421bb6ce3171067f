//! Results of a run: time series, events, statistics and a status.

use crate::solve::Stats;

/// How a run ended. Numerical trouble is a value here, never a panic.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Status {
    /// Reached the end time.
    #[default]
    Success,
    /// The step size fell below the representable minimum at `t`.
    StepSizeTooSmall {
        /// Time [s].
        t: f64,
        /// Step size [s].
        h: f64,
    },
    /// The state became NaN or infinite at `t` and step reduction did not help.
    NonFinite {
        /// Time [s].
        t: f64,
    },
    /// The step budget ran out at `t`.
    MaxSteps {
        /// Time [s].
        t: f64,
        /// Steps taken.
        steps: u64,
    },
    /// The wall-clock budget (`solver.max_wall_s`) ran out at simulated time `t`.
    WallTime {
        /// Time [s].
        t: f64,
        /// Steps taken.
        steps: u64,
    },
    /// A recorder asked to stop (e.g. limit cycle detected) at `t`.
    StoppedByRecorder {
        /// Time [s].
        t: f64,
    },
    /// An event handler asked to stop at `t`.
    StoppedByEvent {
        /// Time [s].
        t: f64,
    },
    /// Guards kept firing at one instant (`count` times at `t`), or `count` events accumulated
    /// within a relative span of 1e-9 before `t`: a chattering or Zeno point.
    EventChatter {
        /// Time [s].
        t: f64,
        /// Events counted.
        count: u32,
    },
}

impl Status {
    /// Did the run complete as asked?
    pub fn is_success(&self) -> bool {
        matches!(self, Status::Success | Status::StoppedByRecorder { .. } | Status::StoppedByEvent { .. })
    }
    /// Short machine-readable name.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Success => "success",
            Status::StepSizeTooSmall { .. } => "step_size_too_small",
            Status::NonFinite { .. } => "non_finite_state",
            Status::MaxSteps { .. } => "max_steps",
            Status::WallTime { .. } => "wall_time",
            Status::StoppedByRecorder { .. } => "stopped_by_recorder",
            Status::StoppedByEvent { .. } => "stopped_by_event",
            Status::EventChatter { .. } => "event_chatter",
        }
    }
}

/// One located event.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Time [s].
    pub t: f64,
    /// Guard index in the system.
    pub index: usize,
    /// Label from the system, e.g. `"stick"`, `"slip"`, `"reversal"`.
    pub kind: &'static str,
    /// The state at the event, after the system's reset (e.g. the velocity snapped to zero).
    pub x: Vec<f64>,
}

/// Recorded time series (column per variable), events, statistics and status.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Solution {
    /// Names of the states.
    pub state_names: Vec<String>,
    /// Names of the outputs.
    pub output_names: Vec<String>,
    /// Sample times [s].
    pub t: Vec<f64>,
    /// `x[i][k]`: state `i` at sample `k`.
    pub x: Vec<Vec<f64>>,
    /// `y[i][k]`: output `i` at sample `k`.
    pub y: Vec<Vec<f64>>,
    /// Events in time order.
    pub events: Vec<Event>,
    /// Step statistics.
    pub stats: Stats,
    /// How the run ended.
    pub status: Status,
    /// Ends of the accepted steps (recorded with [`StepGrid::Record`](super::StepGrid::Record)).
    pub steps: Vec<f64>,
}

impl Solution {
    /// Column of a state or output by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        if let Some(i) = self.state_names.iter().position(|n| n == name) {
            return Some(&self.x[i]);
        }
        self.output_names.iter().position(|n| n == name).map(|i| self.y[i].as_slice())
    }
    /// Times of the events of a kind.
    pub fn event_times(&self, kind: &str) -> Vec<f64> {
        self.events.iter().filter(|e| e.kind == kind).map(|e| e.t).collect()
    }
    /// Final state.
    pub fn last_state(&self) -> Vec<f64> {
        self.x.iter().map(|c| *c.last().unwrap_or(&f64::NAN)).collect()
    }
}
