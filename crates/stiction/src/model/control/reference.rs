//! Reference trajectories `r(t)` with their first two derivatives (for feedforward).

/// A position reference.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// `r = value`.
    Constant(f64),
    /// `r = before` for `t < at`, `after` from `at` on.
    Step { at: f64, before: f64, after: f64 },
    /// `r = offset + rate·max(0, t − start)`.
    Ramp { start: f64, offset: f64, rate: f64 },
    /// `r = offset + amplitude·sin(ω t + phase)`.
    Sine { offset: f64, amplitude: f64, omega: f64, phase: f64 },
    /// Smooth point-to-point move from `from` to `to` over `[start, start + duration]` with
    /// the quintic `10τ³ − 15τ⁴ + 6τ⁵` (zero velocity and acceleration at both ends).
    PointToPoint { from: f64, to: f64, start: f64, duration: f64 },
}

impl Reference {
    /// `(r, ṙ, r̈)` at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Reference::Constant(v) => (*v, 0.0, 0.0),
            Reference::Step { at, before, after } => (if t < *at { *before } else { *after }, 0.0, 0.0),
            Reference::Ramp { start, offset, rate } => {
                if t < *start {
                    (*offset, 0.0, 0.0)
                } else {
                    (offset + rate * (t - start), *rate, 0.0)
                }
            }
            Reference::Sine { offset, amplitude, omega, phase } => {
                let a = omega * t + phase;
                (
                    offset + amplitude * a.sin(),
                    amplitude * omega * a.cos(),
                    -amplitude * omega * omega * a.sin(),
                )
            }
            Reference::PointToPoint { from, to, start, duration } => {
                let tau = ((t - start) / duration).clamp(0.0, 1.0);
                let d = to - from;
                let inside = t > *start && t < start + duration;
                let p = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
                let dp = (30.0 * tau.powi(2) - 60.0 * tau.powi(3) + 30.0 * tau.powi(4)) / duration;
                let ddp = (60.0 * tau - 180.0 * tau.powi(2) + 120.0 * tau.powi(3)) / (duration * duration);
                (from + d * p, if inside { d * dp } else { 0.0 }, if inside { d * ddp } else { 0.0 })
            }
        }
    }
    /// Instants where the reference or a derivative jumps.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Reference::Step { at, .. } => vec![*at],
            Reference::Ramp { start, .. } => vec![*start],
            Reference::PointToPoint { start, duration, .. } => vec![*start, start + duration],
            _ => Vec::new(),
        }
    }
}
