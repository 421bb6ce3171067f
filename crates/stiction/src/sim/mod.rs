//! The one simulation loop ([`Simulator`]): steps, events, stop instants, recording, status.

mod options;
mod recorder;
pub(crate) mod simulator;
mod solution;

pub use options::{Options, Report, StepGrid};
pub use recorder::{
    column_names, EventLog, Flow, MemoryRecorder, NullRecorder, Recorder, Sampling, StateRecorder, Tee,
};
pub use simulator::Simulator;
pub use solution::{Event, Solution, Status};
