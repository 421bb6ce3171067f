//! The one simulation loop ([`Simulator`]): steps, events, stop instants, recording, status.

mod recorder;
pub(crate) mod simulator;
mod solution;

pub use recorder::{
    column_names, EventLog, Flow, MemoryRecorder, NullRecorder, Recorder, Sampling, StateRecorder, Tee,
};
pub use simulator::{Options, Report, Simulator, StepGrid};
pub use solution::{Event, Solution, Status};
