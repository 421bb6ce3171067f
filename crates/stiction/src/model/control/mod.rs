//! Feedback control of the drive: controllers behind one trait, references, and the
//! actuation path (continuous or sampled with ZOH, delay, quantisation, saturation, PWM).
//!
//! Sign convention: the error is `e = r − x` (reference minus measured position) and the
//! controller output `u` is the force/torque (or voltage) applied to the plant.

mod compensation;
mod disturbance;
mod feedback;
mod friction_observer;
mod pid;
mod reset;
mod smc;
mod velocity;

/// Position references are signals of time like inputs (`r`, `ṙ`, `r̈` from `eval`).
pub use crate::model::input::Input as Reference;
pub use compensation::{Feedforward, LuGreObserver};
pub use disturbance::DisturbanceObserver;
pub use feedback::{Actuation, Actuator, Feedback, Sampler};
pub use friction_observer::FrictionObserver;
pub use pid::{AntiWindup, Pid};
pub use reset::ResetIntegral;
pub use smc::{SlidingMode, Surface};
pub use velocity::PiVelocity;

/// What a controller sees at an instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    /// Time [s].
    pub t: f64,
    /// Measured position [m or rad].
    pub x: f64,
    /// Measured velocity [m/s or rad/s].
    pub v: f64,
    /// Reference position.
    pub r: f64,
    /// Reference velocity.
    pub r_dot: f64,
    /// Reference acceleration.
    pub r_ddot: f64,
}

impl Signals {
    /// Position error `e = r − x`.
    pub fn e(&self) -> f64 {
        self.r - self.x
    }
    /// Error rate `ė = ṙ − v`.
    pub fn e_dot(&self) -> f64 {
        self.r_dot - self.v
    }
}

/// A feedback law `u = k(signals, x_c)` with internal states `x_c` and their dynamics.
///
/// Continuous use integrates `x_c` with the plant; sampled use advances them once per sample
/// period `ts` by the forward-Euler update `x_c ← x_c + ts·ẋ_c` (the textbook digital
/// implementation) and holds `u` between samples.
pub trait Controller: Send + Sync + std::fmt::Debug {
    /// Name, e.g. `"pid"`.
    fn name(&self) -> &'static str;
    /// Number of internal states.
    fn n_states(&self) -> usize {
        0
    }
    /// Names of the internal states.
    fn state_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Unsaturated output `u`.
    fn output(&self, s: &Signals, xc: &[f64]) -> f64;
    /// State rates; `u_applied` is the output after actuator limits (for anti-windup).
    fn derivatives(&self, _s: &Signals, _xc: &[f64], _u: f64, _u_applied: f64, _dxc: &mut [f64]) {}
    /// Discrete jump after each sampled update (e.g. an integrator reset); sampled use only.
    fn on_sample(&self, _s: &Signals, _xc: &mut [f64]) {}
    /// Boxed clone.
    fn clone_box(&self) -> Box<dyn Controller>;
}

impl Clone for Box<dyn Controller> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
