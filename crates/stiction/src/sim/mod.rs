//! The one simulation loop ([`Simulator`]): steps, events, stop instants, recording, status.

mod recorder;
mod simulator;
mod solution;

pub use recorder::{Flow, MemoryRecorder, NullRecorder, Recorder, Sampling};
pub use simulator::{Options, Simulator};
pub use solution::{Event, Solution, Status};
