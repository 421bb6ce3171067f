//! Exact level crossings of states, located by the simulator's event machinery.
//!
//! [`Crossings`] wraps any [`OdeSystem`] and adds one guard `±(x_i − level)` per [`Probe`],
//! whose sign flips at each crossing, so every crossing is located by root finding on the
//! dense output (not interpolated between recorded samples). Used for stick-slip periods of
//! dynamic models that have no stick/slip events of their own (LuGre: the contact "sticks"
//! when its velocity falls below a small threshold), for break-away instants and for turning
//! points (velocity zeros).
//!
//! A state held exactly at the level (a contact stuck at `v = 0` under exact stick) is not a
//! crossing: the guard is zero, not negative, so an event fires only when the state leaves
//! the level on the other side. With the level `0` on a velocity this makes a stuck interval
//! a turning point exactly when the motion reverses across it.

use crate::core::{EventAction, OdeSystem};

/// One observed level: state `index` crossing `level`, with the event labels of both
/// directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// State observed.
    pub index: usize,
    /// Level crossed.
    pub level: f64,
    /// Event label of an upward crossing.
    pub up: &'static str,
    /// Event label of a downward crossing.
    pub down: &'static str,
}

impl Probe {
    /// State `index` crossing `level`, labelled `up_crossing` / `down_crossing`.
    pub fn level(index: usize, level: f64) -> Self {
        Probe { index, level, up: "up_crossing", down: "down_crossing" }
    }
    /// Turning points of the position: the velocity state `index` crossing zero upwards is a
    /// `minimum`, downwards a `maximum`.
    pub fn extremum(velocity_index: usize) -> Self {
        Probe { index: velocity_index, level: 0.0, up: "minimum", down: "maximum" }
    }
}

/// One located crossing: its time, direction, and the state and outputs there.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Time [s].
    pub t: f64,
    /// Upward (`true`) or downward.
    pub up: bool,
    /// State at the crossing.
    pub x: Vec<f64>,
    /// Outputs of the wrapped system at the crossing.
    pub y: Vec<f64>,
}

/// A system with crossing detectors.
pub struct Crossings<'a, S: OdeSystem + ?Sized> {
    /// The wrapped system.
    pub inner: &'a mut S,
    /// The observed levels.
    pub probes: Vec<Probe>,
    above: Vec<bool>,
    /// Crossings located, one list per probe, in time order.
    pub log: Vec<Vec<Crossing>>,
}

impl<'a, S: OdeSystem + ?Sized> Crossings<'a, S> {
    /// Observe state `index` of `inner` crossing `level` (one probe).
    pub fn new(inner: &'a mut S, index: usize, level: f64) -> Self {
        Self::with_probes(inner, vec![Probe::level(index, level)])
    }
    /// Observe every probe of `probes`.
    pub fn with_probes(inner: &'a mut S, probes: Vec<Probe>) -> Self {
        let n = probes.len();
        Crossings { inner, probes, above: vec![false; n], log: vec![Vec::new(); n] }
    }
    /// Times of the upward crossings of probe `k` [s].
    pub fn up(&self, k: usize) -> Vec<f64> {
        self.log[k].iter().filter(|c| c.up).map(|c| c.t).collect()
    }
    /// Times of the downward crossings of probe `k` [s].
    pub fn down(&self, k: usize) -> Vec<f64> {
        self.log[k].iter().filter(|c| !c.up).map(|c| c.t).collect()
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for Crossings<'_, S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx)
    }
    // the same states: the inner system's analytic Jacobian holds (the probes are guards)
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        self.inner.jacobian(t, x, jac)
    }
    fn time_derivative(&self, t: f64, x: &[f64], ft: &mut [f64]) -> bool {
        self.inner.time_derivative(t, x, ft)
    }
    fn n_events(&self) -> usize {
        self.inner.n_events() + self.probes.len()
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let n = self.inner.n_events();
        self.inner.events(t, x, &mut g[..n]);
        for (k, p) in self.probes.iter().enumerate() {
            let d = x[p.index] - p.level;
            // Guard is >= 0 on the current side; 0 exactly at the level counts as "below".
            g[n + k] = if self.above[k] { d } else { -d };
        }
    }
    fn on_event(&mut self, t: f64, x: &mut [f64], index: usize) -> (EventAction, &'static str) {
        let n = self.inner.n_events();
        if index < n {
            return self.inner.on_event(t, x, index);
        }
        let k = index - n;
        self.above[k] = !self.above[k];
        let mut y = vec![0.0; self.inner.output_names().len()];
        self.inner.outputs(t, x, &mut y);
        let up = self.above[k];
        self.log[k].push(Crossing { t, up, x: x.to_vec(), y });
        (EventAction::Continue, if up { self.probes[k].up } else { self.probes[k].down })
    }
    fn max_step(&self) -> f64 {
        self.inner.max_step()
    }
    fn next_tstop(&self, t: f64) -> Option<f64> {
        self.inner.next_tstop(t)
    }
    fn on_tstop(&mut self, t: f64, x: &mut [f64]) {
        self.inner.on_tstop(t, x)
    }
    fn init(&mut self, t: f64, x: &mut [f64]) {
        self.inner.init(t, x);
        for (k, p) in self.probes.iter().enumerate() {
            self.above[k] = x[p.index] > p.level;
        }
    }
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
    fn output_names(&self) -> Vec<String> {
        self.inner.output_names()
    }
    fn outputs(&self, t: f64, x: &[f64], y: &mut [f64]) {
        self.inner.outputs(t, x, y)
    }
}
