//! PI velocity control (lecture seeds/000, Part II): `u = Kp (r − v) + Ki ∫(r − v) dt` with
//! the reference `r` read as a velocity [m/s]. With viscous friction `σ` the loop is
//! `m s² + (Kp + σ) s + Ki`: critically damped at `Kp + σ = sqrt(4 m Ki)`; the disturbance
//! sensitivity is `L(s) = s / (m s² + (Kp + σ) s + Ki)`.

use super::{Controller, Signals};

/// PI velocity controller.
#[derive(Debug, Clone, PartialEq)]
pub struct PiVelocity {
    /// Proportional gain `Kp` [N·s/m].
    pub kp: f64,
    /// Integral gain `Ki` [N/m].
    pub ki: f64,
}

impl Controller for PiVelocity {
    fn name(&self) -> &'static str {
        "pi_velocity"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn state_names(&self) -> Vec<String> {
        vec!["integral_ev".into()]
    }
    fn output(&self, s: &Signals, xc: &[f64]) -> f64 {
        self.kp * (s.r - s.v) + self.ki * xc[0]
    }
    fn derivatives(&self, s: &Signals, _xc: &[f64], _u: f64, _ua: f64, dxc: &mut [f64]) {
        dxc[0] = s.r - s.v;
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
