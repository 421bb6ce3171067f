//! Disturbance observer (Ohnishi's DOB; e.g. K. Ohnishi, M. Shibata, T. Murakami, "Motion
//! control for advanced mechatronics", IEEE/ASME TMech 1(1), 1996) on the nominal mass `m_n`:
//! `d̂ = Q(s) (u − m_n s v)`, `Q(s) = 1/(τ s + 1)`, realised without differentiating `v` through
//! `ξ = d̂ + m_n v/τ`, `ξ̇ = (u − d̂)/τ`; the control is `u = u_fb + d̂`. Friction and load
//! forces below the bandwidth `1/τ` are cancelled.

use super::{Controller, Signals};

/// `u = inner + d̂`.
#[derive(Debug, Clone)]
pub struct DisturbanceObserver {
    /// The feedback law.
    pub inner: Box<dyn Controller>,
    /// Nominal mass `m_n` [kg].
    pub mass: f64,
    /// Filter time constant `τ` [s].
    pub tau: f64,
}

impl DisturbanceObserver {
    /// The disturbance estimate `d̂` [N].
    pub fn estimate(&self, s: &Signals, xi: f64) -> f64 {
        xi - self.mass * s.v / self.tau
    }
}

impl Controller for DisturbanceObserver {
    fn name(&self) -> &'static str {
        "disturbance_observer"
    }
    fn n_states(&self) -> usize {
        self.inner.n_states() + 1
    }
    fn state_names(&self) -> Vec<String> {
        let mut n = self.inner.state_names();
        n.push("dob_xi".into());
        n
    }
    fn output(&self, s: &Signals, xc: &[f64]) -> f64 {
        let ni = self.inner.n_states();
        self.inner.output(s, &xc[..ni]) + self.estimate(s, xc[ni])
    }
    fn derivatives(&self, s: &Signals, xc: &[f64], u: f64, ua: f64, dxc: &mut [f64]) {
        let ni = self.inner.n_states();
        let d = self.estimate(s, xc[ni]);
        self.inner.derivatives(s, &xc[..ni], u - d, ua - d, &mut dxc[..ni]);
        dxc[ni] = (ua - d) / self.tau;
    }
    fn on_sample(&self, s: &Signals, xc: &mut [f64]) {
        let ni = self.inner.n_states();
        self.inner.on_sample(s, &mut xc[..ni]);
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
