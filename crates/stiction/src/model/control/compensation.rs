//! Friction compensation added to a feedback law.
//!
//! * Model-based feedforward: `u = u_fb + F̂(ṙ) (+ m r̈)`, `F̂` from any friction model driven
//!   by the reference motion (`x = r`, `v = ṙ`; a dynamic model's states are integrated with
//!   the loop) — Coulomb, Stribeck, LuGre feedforward alike.
//! * LuGre observer (Canudas de Wit et al. 1995, Section V, eqs. (12)-(14)):
//!   `ẑ' = v − σ0 |v| ẑ / g(v) − k e_p`, `F̂ = σ0 ẑ + σ1 ẑ' + σ2 v`, `u = u_fb + F̂ (+ m r̈)`,
//!   with the paper's error `e_p = x − x_d` and the measured velocity `v`; the paper's example
//!   uses `k = 10`.

use super::{Controller, Signals};
use crate::model::friction::{Contact, FrictionModel, LuGre};

/// `u = inner + F̂(reference motion) + m r̈`.
#[derive(Debug, Clone)]
pub struct Feedforward {
    /// The feedback law.
    pub inner: Box<dyn Controller>,
    /// The friction model used for compensation.
    pub model: Box<dyn FrictionModel>,
    /// Inertia feedforward `m` [kg] (0: none).
    pub mass: f64,
}

impl Controller for Feedforward {
    fn name(&self) -> &'static str {
        "feedforward"
    }
    fn n_states(&self) -> usize {
        self.inner.n_states() + self.model.n_states()
    }
    fn state_names(&self) -> Vec<String> {
        let mut n = self.inner.state_names();
        n.extend(self.model.state_names().into_iter().map(|s| format!("ff_{s}")));
        n
    }
    fn output(&self, s: &Signals, xc: &[f64]) -> f64 {
        let ni = self.inner.n_states();
        let c = Contact::moving(s.r, s.r_dot);
        self.inner.output(s, &xc[..ni]) + self.model.force(&c, &xc[ni..]) + self.mass * s.r_ddot
    }
    fn derivatives(&self, s: &Signals, xc: &[f64], u: f64, ua: f64, dxc: &mut [f64]) {
        let ni = self.inner.n_states();
        self.inner.derivatives(s, &xc[..ni], u, ua, &mut dxc[..ni]);
        self.model.derivatives(&Contact::moving(s.r, s.r_dot), &xc[ni..], &mut dxc[ni..]);
    }
    fn on_sample(&self, s: &Signals, xc: &mut [f64]) {
        let ni = self.inner.n_states();
        self.inner.on_sample(s, &mut xc[..ni]);
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// Observer-based LuGre compensation.
#[derive(Debug, Clone)]
pub struct LuGreObserver {
    /// The feedback law `H(p)`.
    pub inner: Box<dyn Controller>,
    /// The model the observer runs.
    pub model: LuGre,
    /// Observer gain `k` [m/(m·s)] on the position error.
    pub k: f64,
    /// Inertia feedforward `m` [kg] (0: none).
    pub mass: f64,
}

impl LuGreObserver {
    fn zhat_dot(&self, s: &Signals, zhat: f64) -> f64 {
        self.model.zdot(s.v, zhat) - self.k * (s.x - s.r)
    }
    /// The friction estimate `F̂` [N].
    pub fn estimate(&self, s: &Signals, zhat: f64) -> f64 {
        let m = &self.model;
        m.sigma0 * zhat + m.sigma1_at(s.v) * self.zhat_dot(s, zhat) + m.sigma2 * s.v
    }
}

impl Controller for LuGreObserver {
    fn name(&self) -> &'static str {
        "lugre_observer"
    }
    fn n_states(&self) -> usize {
        self.inner.n_states() + 1
    }
    fn state_names(&self) -> Vec<String> {
        let mut n = self.inner.state_names();
        n.push("z_hat".into());
        n
    }
    fn output(&self, s: &Signals, xc: &[f64]) -> f64 {
        let ni = self.inner.n_states();
        self.inner.output(s, &xc[..ni]) + self.estimate(s, xc[ni]) + self.mass * s.r_ddot
    }
    fn derivatives(&self, s: &Signals, xc: &[f64], u: f64, ua: f64, dxc: &mut [f64]) {
        let ni = self.inner.n_states();
        self.inner.derivatives(s, &xc[..ni], u, ua, &mut dxc[..ni]);
        dxc[ni] = self.zhat_dot(s, xc[ni]);
    }
    fn on_sample(&self, s: &Signals, xc: &mut [f64]) {
        let ni = self.inner.n_states();
        self.inner.on_sample(s, &mut xc[..ni]);
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
