//! Reset integral control: PID whose integrator is reset to zero when the position error
//! changes sign (a Clegg-type reset), after the idea of W. Beerens, A. Bisoffi, L. Zaccarian,
//! W. Heemels, H. Nijmeijer, N. van de Wouw, "Reset integral control for improved settling of
//! PID-based motion systems with friction", Automatica 107, 2019: the integral built up while
//! the mass was stuck is what drives the overshoot into the next stick phase; removing it at
//! the error's zero crossing shortens the stick-slip sequence.
//!
//! Caution: the paper's exact jump set (its sign conditions on error, velocity and integrator
//! state) could not be checked here; this is the plain zero-crossing reset. It acts at sample
//! instants: use it with `[sampling]` (a continuous run integrates it as a plain PID).

use super::{Controller, Pid, Signals};

/// PID with integrator reset at error zero crossings. States `[integral_e, previous_e]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ResetIntegral {
    /// The PID gains (filter and anti-windup options of `pid` are not used).
    pub pid: Pid,
}

impl Controller for ResetIntegral {
    fn name(&self) -> &'static str {
        "reset_integral"
    }
    fn n_states(&self) -> usize {
        2
    }
    fn state_names(&self) -> Vec<String> {
        vec!["integral_e".into(), "previous_e".into()]
    }
    fn output(&self, s: &Signals, xc: &[f64]) -> f64 {
        self.pid.kp * s.e() + self.pid.ki * xc[0] + self.pid.kd * s.e_dot()
    }
    fn derivatives(&self, s: &Signals, _xc: &[f64], _u: f64, _ua: f64, dxc: &mut [f64]) {
        dxc[0] = s.e();
        dxc[1] = 0.0;
    }
    fn on_sample(&self, s: &Signals, xc: &mut [f64]) {
        let e = s.e();
        if e * xc[1] < 0.0 {
            xc[0] = 0.0;
        }
        xc[1] = e;
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn integrator_resets_exactly_at_an_error_sign_change() {
        let c = ResetIntegral { pid: Pid::pid(1.0, 1.0, 0.0) };
        let mut xc = [0.7, 0.2]; // integral, previous error (positive)
        c.on_sample(&Signals { r: 1.0, x: 0.9, ..Signals::default() }, &mut xc); // e = 0.1: same sign
        assert_eq!(xc[0], 0.7, "no reset while the error keeps its sign");
        assert!((xc[1] - 0.1).abs() < 1e-15);
        c.on_sample(&Signals { r: 1.0, x: 1.05, ..Signals::default() }, &mut xc); // e < 0: reset
        assert_eq!(xc[0], 0.0);
        assert!(xc[1] < 0.0);
    }
}
