//! Exact level crossings of one state, located by the simulator's event machinery.
//!
//! [`Crossings`] wraps any [`OdeSystem`] and adds one guard `±(x_i − level)` whose sign
//! flips at each crossing, so every crossing is located by root finding on the dense output
//! (not interpolated between recorded samples). Used for stick-slip periods of dynamic
//! models that have no stick/slip events of their own (LuGre: the contact "sticks" when
//! its velocity falls below a small threshold).

use crate::core::{EventAction, OdeSystem};

/// A system with an extra crossing detector on state `index` at `level`.
pub struct Crossings<'a, S: OdeSystem + ?Sized> {
    /// The wrapped system.
    pub inner: &'a mut S,
    /// State observed.
    pub index: usize,
    /// Level crossed.
    pub level: f64,
    above: bool,
    /// Times of upward crossings [s].
    pub up: Vec<f64>,
    /// Times of downward crossings [s].
    pub down: Vec<f64>,
    /// Outputs of the wrapped system at each upward crossing.
    pub up_outputs: Vec<Vec<f64>>,
}

impl<'a, S: OdeSystem + ?Sized> Crossings<'a, S> {
    /// Observe state `index` of `inner` crossing `level`.
    pub fn new(inner: &'a mut S, index: usize, level: f64) -> Self {
        Crossings {
            inner,
            index,
            level,
            above: false,
            up: Vec::new(),
            down: Vec::new(),
            up_outputs: Vec::new(),
        }
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for Crossings<'_, S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx)
    }
    fn n_events(&self) -> usize {
        self.inner.n_events() + 1
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let n = self.inner.n_events();
        self.inner.events(t, x, &mut g[..n]);
        let d = x[self.index] - self.level;
        // Guard is >= 0 on the current side; 0 exactly at the level counts as "below".
        g[n] = if self.above { d } else { -d };
    }
    fn on_event(&mut self, t: f64, x: &mut [f64], index: usize) -> (EventAction, &'static str) {
        if index < self.inner.n_events() {
            return self.inner.on_event(t, x, index);
        }
        self.above = !self.above;
        if self.above {
            self.up.push(t);
            let mut y = vec![0.0; self.inner.output_names().len()];
            self.inner.outputs(t, x, &mut y);
            self.up_outputs.push(y);
            (EventAction::Continue, "up_crossing")
        } else {
            self.down.push(t);
            (EventAction::Continue, "down_crossing")
        }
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
        self.above = x[self.index] > self.level;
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
