//! Error norms and step-size control.

/// Mixed absolute/relative tolerance: component `i` is scaled by `atol + rtol·max(|x0_i|, |x1_i|)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance [-].
    pub rtol: f64,
    /// Absolute tolerance [state units].
    pub atol: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance { rtol: 1e-8, atol: 1e-10 }
    }
}

impl Tolerance {
    /// RMS norm of `err` scaled componentwise (Hairer–Wanner II, IV.8).
    pub fn norm(&self, err: &[f64], x0: &[f64], x1: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..err.len() {
            let sc = self.atol + self.rtol * x0[i].abs().max(x1[i].abs());
            let r = err[i] / sc;
            s += r * r;
        }
        (s / err.len().max(1) as f64).sqrt()
    }
}

/// Factor for the next step size from a scaled error norm `err` (≤ 1 accepted), the error
/// order `q` and whether the last attempt was a rejection (then no growth).
pub fn step_factor(err: f64, q: u32, after_reject: bool) -> f64 {
    const SAFETY: f64 = 0.9;
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 5.0;
    if !err.is_finite() {
        return 0.25;
    }
    let f = if err == 0.0 { FAC_MAX } else { SAFETY * err.powf(-1.0 / (q as f64 + 1.0)) };
    let max = if after_reject { 1.0 } else { FAC_MAX };
    f.clamp(FAC_MIN, max)
}
