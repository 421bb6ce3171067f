//! P, PD, PI and PID control with a filtered derivative and anti-windup:
//!
//! `u = Kp e + Ki ∫e dt + Kd ė_f (+ m_ff r̈)`, `e = r − x`, with the derivative of the error either
//! ideal (`Tf = 0`: `ė = ṙ − v` from the measured velocity) or filtered,
//! `ė_f = (e − x_f)/Tf`, `ẋ_f = (e − x_f)/Tf` (first-order filter `s/(Tf s + 1)`).
//!
//! Anti-windup (Åström & Hägglund, *Advanced PID Control*, 2006, §3.5): by clamping
//! (conditional integration: the integrator stops while the actuator saturates and the error
//! would drive it further) or by back-calculation, `İ = e + (u_applied − u)/(Ki Tt)`.
//! The LuGre paper's PID (`u = −Kv ẋ − Kp e − Ki ∫e`, `e = x − xd`) is `Kd = Kv` with a
//! constant reference. Clamping in continuous use is solved exactly (`clamping.rs`): where the
//! integrator would wind the output out and the stopped integrator lets it fall back, the
//! output slides along the limit.

use super::{Controller, Signals};

/// Anti-windup scheme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AntiWindup {
    /// No protection.
    None,
    /// Conditional integration.
    Clamping,
    /// Back-calculation with tracking time constant `tt` [s].
    BackCalculation {
        /// Tracking time constant [s].
        tt: f64,
    },
}

/// PID family. `ki = 0` gives P/PD (no integrator state), `kd = 0` P/PI.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    /// Proportional gain `Kp` [N/m].
    pub kp: f64,
    /// Integral gain `Ki` [N/(m·s)].
    pub ki: f64,
    /// Derivative gain `Kd` [N·s/m].
    pub kd: f64,
    /// Derivative filter time constant `Tf` [s] (0: ideal derivative from measured velocity).
    pub tf: f64,
    /// Anti-windup scheme.
    pub anti_windup: AntiWindup,
    /// Inertia feedforward `m_ff r̈` [kg] (0: none).
    pub mass_ff: f64,
}

impl Pid {
    /// P control.
    pub fn p(kp: f64) -> Self {
        Pid { kp, ki: 0.0, kd: 0.0, tf: 0.0, anti_windup: AntiWindup::None, mass_ff: 0.0 }
    }
    /// PD control with ideal derivative.
    pub fn pd(kp: f64, kd: f64) -> Self {
        Pid { kd, ..Pid::p(kp) }
    }
    /// PID control with ideal derivative.
    pub fn pid(kp: f64, ki: f64, kd: f64) -> Self {
        Pid { ki, ..Pid::pd(kp, kd) }
    }
    fn has_integrator(&self) -> bool {
        self.ki != 0.0
    }
    fn has_filter(&self) -> bool {
        self.kd != 0.0 && self.tf > 0.0
    }
    /// Clamping anti-windup carries a mode state (continuous use).
    pub(super) fn has_clamp_mode(&self) -> bool {
        self.has_integrator() && self.anti_windup == AntiWindup::Clamping
    }
    /// Index of the clamping mode state.
    pub(super) fn clamp_index(&self) -> usize {
        usize::from(self.has_integrator()) + usize::from(self.has_filter())
    }
    /// The output without the integral term, `Kp e + Kd ė_f + m_ff r̈`.
    pub(super) fn proportional_part(&self, s: &Signals, xc: &[f64]) -> f64 {
        let e = s.e();
        let mut u = self.kp * e + self.mass_ff * s.r_ddot;
        if self.kd != 0.0 {
            let k = usize::from(self.has_integrator());
            u += self.kd * if self.has_filter() { (e - xc[k]) / self.tf } else { s.e_dot() };
        }
        u
    }
    /// Time derivative of [`Self::proportional_part`] (needs the plant acceleration `s.a`
    /// for the ideal derivative and the reference jerk for the inertia feedforward).
    pub(super) fn proportional_rate(&self, s: &Signals, xc: &[f64]) -> f64 {
        let e_dot = s.e_dot();
        let mut r = self.kp * e_dot + self.mass_ff * s.r_jerk;
        if self.kd != 0.0 {
            r += self.kd
                * if self.has_filter() {
                    let k = usize::from(self.has_integrator());
                    (e_dot - (s.e() - xc[k]) / self.tf) / self.tf
                } else {
                    s.r_ddot - s.a
                };
        }
        r
    }
}

impl Controller for Pid {
    fn name(&self) -> &'static str {
        "pid"
    }
    fn n_states(&self) -> usize {
        self.clamp_index() + usize::from(self.has_clamp_mode())
    }
    fn state_names(&self) -> Vec<String> {
        let mut n = Vec::new();
        if self.has_integrator() {
            n.push("integral_e".into());
        }
        if self.has_filter() {
            n.push("deriv_filter".into());
        }
        if self.has_clamp_mode() {
            n.push("clamp_mode".into());
        }
        n
    }
    fn output(&self, s: &Signals, xc: &[f64]) -> f64 {
        if let Some(held) = self.limited_output(s, xc) {
            return held;
        }
        let i = if self.has_integrator() { self.ki * xc[0] } else { 0.0 };
        self.proportional_part(s, xc) + i
    }
    fn derivatives(&self, s: &Signals, xc: &[f64], u: f64, u_applied: f64, dxc: &mut [f64]) {
        let e = s.e();
        let mut k = 0;
        if self.has_integrator() {
            dxc[0] = match self.anti_windup {
                AntiWindup::None => e,
                AntiWindup::Clamping => match self.clamped_integral_rate(s, xc) {
                    Some(rate) => rate,
                    // sampled, or the limit is not on this law's output: the rule as written
                    None if u != u_applied && e * u > 0.0 => 0.0,
                    None => e,
                },
                AntiWindup::BackCalculation { tt } => e + (u_applied - u) / (self.ki * tt),
            };
            k = 1;
        }
        if self.has_filter() {
            dxc[k] = (e - xc[k]) / self.tf;
        }
        if self.has_clamp_mode() {
            dxc[self.clamp_index()] = 0.0;
        }
    }
    fn limits_output(&self, s: &Signals) -> bool {
        self.has_clamp_mode() && s.u_band.is_some()
    }
    fn n_guards(&self) -> usize {
        if self.has_clamp_mode() {
            2
        } else {
            0
        }
    }
    fn guards(&self, s: &Signals, xc: &[f64], g: &mut [f64]) {
        self.clamp_guards(s, xc, g);
    }
    fn on_guard(&self, k: usize, s: &Signals, xc: &mut [f64]) -> &'static str {
        self.clamp_transition(k, s, xc)
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
