//! The `OdeSystem` trait: where the numerical layer (`solve`, `sim`) meets the models.

/// What an event handler asks the simulator to do after it ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventAction {
    /// Restart integration from the (possibly modified) state.
    Continue,
    /// End the run with status `StoppedByEvent`.
    Stop,
}

/// A hybrid ODE system `dx/dt = f(t, x, q)` with a small discrete state `q` held inside the
/// implementor.
///
/// * `rhs` is pure: it must not change anything.
/// * Switching functions (`events`) are *guards*: each is `> 0` (or `= 0` at the instant a
///   mode is entered) while the current discrete mode is valid. The simulator locates the
///   instant a guard becomes negative by root finding on the dense output and calls
///   `on_event`, the only place besides `on_tstop` where the discrete state may change.
/// * Scheduled instants (`next_tstop`) are hit exactly; sampled controllers and input
///   discontinuities hang on them.
pub trait OdeSystem {
    /// Number of continuous states.
    fn dim(&self) -> usize;

    /// Right-hand side `dx = f(t, x)` for the current discrete mode.
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]);

    /// Analytic Jacobian `∂f/∂x` at `(t, x)` for the current discrete mode, row-major into
    /// `jac` (`dim() × dim()`). Returns `false` (the default) where the system has none; the
    /// implicit steppers then difference `rhs` column by column (`dim()` extra calls).
    fn jacobian(&self, _t: f64, _x: &[f64], _jac: &mut [f64]) -> bool {
        false
    }

    /// Analytic `∂f/∂t` at `(t, x)` into `ft` (length `dim()`), asked for only where
    /// [`OdeSystem::jacobian`] answered: `false` (the default) and the stepper differences
    /// `rhs` in `t` (one extra call).
    fn time_derivative(&self, _t: f64, _x: &[f64], _ft: &mut [f64]) -> bool {
        false
    }

    /// Number of guard functions (constant over a run; a guard that no longer applies
    /// returns a positive value).
    fn n_events(&self) -> usize {
        0
    }

    /// Evaluate the guard functions into `g` (length `n_events()`).
    fn events(&self, _t: f64, _x: &[f64], _g: &mut [f64]) {}

    /// Guard `index` crossed zero at time `t`; `x` is the state there and may be modified
    /// (e.g. a velocity snapped to exactly zero). Returns a short label for the event log
    /// and what to do next.
    fn on_event(&mut self, _t: f64, _x: &mut [f64], _index: usize) -> (EventAction, &'static str) {
        (EventAction::Continue, "event")
    }

    /// The first scheduled instant strictly after `t`, if any.
    fn next_tstop(&self, _t: f64) -> Option<f64> {
        None
    }

    /// Largest step the system allows [s] (e.g. a fraction of an input's period, so no guard
    /// crossing can hide inside one step).
    fn max_step(&self) -> f64 {
        f64::INFINITY
    }

    /// Called when the integration reaches a scheduled instant.
    fn on_tstop(&mut self, _t: f64, _x: &mut [f64]) {}

    /// Called once before integration starts: settle the discrete mode for the initial state.
    fn init(&mut self, _t: f64, _x: &mut [f64]) {}

    /// Names of the continuous states (length `dim()`).
    fn state_names(&self) -> Vec<String> {
        (0..self.dim()).map(|i| format!("x{i}")).collect()
    }

    /// Names of algebraic outputs recorded beside the states (e.g. the friction force).
    fn output_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Evaluate the outputs at `(t, x)` into `y` (length `output_names().len()`).
    fn outputs(&self, _t: f64, _x: &[f64], _y: &mut [f64]) {}
}

/// A boxed system is a system (systems built from files are boxed trait objects).
impl<T: OdeSystem + ?Sized> OdeSystem for Box<T> {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        (**self).rhs(t, x, dx)
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        (**self).jacobian(t, x, jac)
    }
    fn time_derivative(&self, t: f64, x: &[f64], ft: &mut [f64]) -> bool {
        (**self).time_derivative(t, x, ft)
    }
    fn n_events(&self) -> usize {
        (**self).n_events()
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        (**self).events(t, x, g)
    }
    fn on_event(&mut self, t: f64, x: &mut [f64], index: usize) -> (EventAction, &'static str) {
        (**self).on_event(t, x, index)
    }
    fn next_tstop(&self, t: f64) -> Option<f64> {
        (**self).next_tstop(t)
    }
    fn on_tstop(&mut self, t: f64, x: &mut [f64]) {
        (**self).on_tstop(t, x)
    }
    fn max_step(&self) -> f64 {
        (**self).max_step()
    }
    fn init(&mut self, t: f64, x: &mut [f64]) {
        (**self).init(t, x)
    }
    fn state_names(&self) -> Vec<String> {
        (**self).state_names()
    }
    fn output_names(&self) -> Vec<String> {
        (**self).output_names()
    }
    fn outputs(&self, t: f64, x: &[f64], y: &mut [f64]) {
        (**self).outputs(t, x, y)
    }
}
