//! Sliding-mode laws, sampled (as digital controllers run them) or continuous: continuous
//! use is the exact Filippov solution (sliding with the equivalent control, see
//! `filippov.rs`), not an integrator chattering through `sgn(s)`.
//!
//! With the tracking error `ε = x − r` and its rate `ε̇ = v − ṙ`:
//! * relay: `u = −k sgn(s)`, `s = ε̇ + λ ε`;
//! * terminal: `u = −k sgn(s)`, `s = ε̇ + β |ε|^{q/p} sgn ε` (`0 < q/p < 1`: finite-time);
//! * time-optimal terminal (M. Ruderman, lecture seeds/000 Part III): `u = −U sgn(s)`,
//!   `s = ε + α m U^{−1} ε̇² sgn(ε̇)`; sliding mode for `α > 1/2`, twisting for
//!   `0 < α ≤ 1/2`; from rest at `ε0` the exact system reaches the origin at
//!   `T = 2 sqrt((α + 1/2) m |ε0| / U)`.

use super::{Controller, Relay, Signals};

use crate::model::friction::sgn;

/// Which sliding surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Surface {
    /// `s = ε̇ + λ ε`.
    Linear {
        /// Surface slope λ [1/s].
        lambda: f64,
    },
    /// `s = ε̇ + β |ε|^{q/p} sgn ε`.
    Terminal {
        /// Surface gain β.
        beta: f64,
        /// Exponent q/p in (0, 1).
        q_over_p: f64,
    },
    /// `s = ε + α m/U ε̇² sgn ε̇` (with `U = k`).
    TimeOptimal {
        /// Surface factor α.
        alpha: f64,
        /// The mass the law assumes [kg].
        m: f64,
    },
}

/// `u = −k sgn(s(ε, ε̇))`.
#[derive(Debug, Clone, PartialEq)]
pub struct SlidingMode {
    /// Relay amplitude `k` (`U`) [N].
    pub k: f64,
    /// The surface.
    pub surface: Surface,
}

impl SlidingMode {
    /// The surface value at the signals.
    pub fn s(&self, sig: &Signals) -> f64 {
        let (e, de) = (sig.x - sig.r, sig.v - sig.r_dot);
        match self.surface {
            Surface::Linear { lambda } => de + lambda * e,
            Surface::Terminal { beta, q_over_p } => de + beta * e.abs().powf(q_over_p) * sgn(e),
            Surface::TimeOptimal { alpha, m } => e + alpha * m / self.k * de * de * sgn(de),
        }
    }
}

impl Controller for SlidingMode {
    fn name(&self) -> &'static str {
        match self.surface {
            Surface::Linear { .. } => "relay_smc",
            Surface::Terminal { .. } => "terminal_smc",
            Surface::TimeOptimal { .. } => "time_optimal_smc",
        }
    }
    fn output(&self, s: &Signals, _xc: &[f64]) -> f64 {
        -self.k * sgn(self.s(s))
    }
    fn relay(&self, sig: &Signals, _xc: &[f64]) -> Option<Relay> {
        let (e, de) = (sig.x - sig.r, sig.v - sig.r_dot);
        // partial derivatives of s(ε, ε̇)
        let (s_e, s_de, singular_at_rest, s_v_kink) = match self.surface {
            Surface::Linear { lambda } => (lambda, 1.0, false, 0.0),
            Surface::Terminal { beta, q_over_p } => {
                let s_e = if e == 0.0 { 0.0 } else { beta * q_over_p * e.abs().powf(q_over_p - 1.0) };
                (s_e, 1.0, true, 0.0)
            }
            Surface::TimeOptimal { alpha, m } => {
                let kink = 2.0 * alpha * m / self.k;
                (1.0, kink * de.abs(), true, kink)
            }
        };
        Some(Relay {
            s: self.s(sig),
            s_x: s_e,
            s_v: s_de,
            s_t: -s_e * sig.r_dot - s_de * sig.r_ddot,
            lo: -self.k,
            hi: self.k,
            rate: de,
            singular_at_rest,
            s_v_kink,
        })
    }
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
