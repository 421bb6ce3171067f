//! Recording as a push sink: the simulator pushes samples and events; a recorder keeps them
//! (in memory, on disk) or drops them, and may stop the run.

use super::solution::{Event, Solution};

/// Which instants the simulator pushes to the recorder.
#[derive(Debug, Clone, PartialEq)]
pub enum Sampling {
    /// Every accepted step, plus both sides of every event.
    EverySteps,
    /// A fixed output interval `dt` [s] from the start time (dense output), plus the end.
    Interval(f64),
    /// Nothing but the start and end states.
    None,
    /// Exactly these instants [s] (ascending; dense output), and nothing else: neither the
    /// start nor the end unless listed.
    At(std::sync::Arc<[f64]>),
}

/// Whether the run goes on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Keep going.
    Continue,
    /// Stop the run (status `StoppedByRecorder`).
    Stop,
}

/// The names of a sample's columns in order: `t`, the states, the outputs (what every
/// recorder's `begin` is told, as one list).
pub fn column_names<'a>(state_names: &'a [String], output_names: &'a [String]) -> Vec<&'a str> {
    std::iter::once("t").chain(state_names.iter().chain(output_names).map(String::as_str)).collect()
}

/// A push sink for samples and events.
pub trait Recorder {
    /// Called once with the column names.
    fn begin(&mut self, _state_names: &[String], _output_names: &[String]) {}
    /// One sample: time, states, outputs.
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow;
    /// One located event.
    fn event(&mut self, _e: &Event) -> Flow {
        Flow::Continue
    }
    /// Does `sample` read the outputs? A recorder that keeps states only says no, and the
    /// simulator does not evaluate them (for a fit of a state at 20 001 instants the outputs —
    /// the input, the friction force — cost as much as the integration).
    fn wants_outputs(&self) -> bool {
        true
    }
}

/// Keeps one state's samples (and reads no outputs).
#[derive(Debug, Clone, Default)]
pub struct StateRecorder {
    /// Index of the state kept.
    pub index: usize,
    /// Its samples.
    pub values: Vec<f64>,
}

impl Recorder for StateRecorder {
    fn sample(&mut self, _t: f64, x: &[f64], _y: &[f64]) -> Flow {
        self.values.push(x[self.index]);
        Flow::Continue
    }
    fn wants_outputs(&self) -> bool {
        false
    }
}

/// Keeps nothing.
pub struct NullRecorder;

impl Recorder for NullRecorder {
    fn sample(&mut self, _t: f64, _x: &[f64], _y: &[f64]) -> Flow {
        Flow::Continue
    }
}

/// Keeps every sample and event in memory, as a [`Solution`].
#[derive(Default)]
pub struct MemoryRecorder {
    /// What was recorded so far.
    pub sol: Solution,
}

impl Recorder for MemoryRecorder {
    fn begin(&mut self, s: &[String], o: &[String]) {
        self.sol.state_names = s.to_vec();
        self.sol.output_names = o.to_vec();
        self.sol.x = vec![Vec::new(); s.len()];
        self.sol.y = vec![Vec::new(); o.len()];
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        self.sol.t.push(t);
        for (c, v) in self.sol.x.iter_mut().zip(x) {
            c.push(*v);
        }
        for (c, v) in self.sol.y.iter_mut().zip(y) {
            c.push(*v);
        }
        Flow::Continue
    }
    fn event(&mut self, e: &Event) -> Flow {
        self.sol.events.push(e.clone());
        Flow::Continue
    }
}

/// Keeps the first `capacity` events and counts the rest.
pub struct EventLog {
    /// Kept events.
    pub events: Vec<Event>,
    /// All events seen.
    pub count: u64,
    /// All events seen, counted by kind (in order of first appearance).
    pub kinds: Vec<(&'static str, u64)>,
    capacity: usize,
}

impl EventLog {
    /// A log keeping at most `capacity` events.
    pub fn new(capacity: usize) -> Self {
        EventLog { events: Vec::new(), count: 0, kinds: Vec::new(), capacity }
    }
}

impl Recorder for EventLog {
    fn sample(&mut self, _t: f64, _x: &[f64], _y: &[f64]) -> Flow {
        Flow::Continue
    }
    fn event(&mut self, e: &Event) -> Flow {
        self.count += 1;
        match self.kinds.iter_mut().find(|(k, _)| *k == e.kind) {
            Some((_, n)) => *n += 1,
            None => self.kinds.push((e.kind, 1)),
        }
        if self.events.len() < self.capacity {
            self.events.push(e.clone());
        }
        Flow::Continue
    }
}

/// Pushes to several recorders; stops when any asks to.
pub struct Tee<'a>(pub Vec<&'a mut dyn Recorder>);

impl Recorder for Tee<'_> {
    fn begin(&mut self, s: &[String], o: &[String]) {
        for r in &mut self.0 {
            r.begin(s, o);
        }
    }
    fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> Flow {
        let mut flow = Flow::Continue;
        for r in &mut self.0 {
            if r.sample(t, x, y) == Flow::Stop {
                flow = Flow::Stop;
            }
        }
        flow
    }
    fn event(&mut self, e: &Event) -> Flow {
        let mut flow = Flow::Continue;
        for r in &mut self.0 {
            if r.event(e) == Flow::Stop {
                flow = Flow::Stop;
            }
        }
        flow
    }
}
