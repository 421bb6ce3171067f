//! Signals of time: applied inputs `u(t)` [N or N·m] and position references `r(t)` [m]
//! (one type, `Reference` is an alias), with their first two derivatives (for feedforward)
//! and their breakpoints (where the simulator must land).

use super::samples::Samples;
use crate::core::{ParamError, ParamTable, REQUIRED};

// The tables of the signal types. Unit `u` is the signal's own: N (N·m, V) for an input,
// m for a position reference, m/s for a kinematic drive's velocity or a velocity reference.
crate::param_table! {
    /// `type = "constant"`: `u = value`.
    pub struct ConstantParams ("constant") {
        value: f64 = 0.0; Finite, "u", "value";
    }
}
crate::param_table! {
    /// `type = "step"`: `before` until `at`, then `after`.
    pub struct StepParams ("step") {
        at: f64 = 0.0; Finite, "s", "switching time";
        before: f64 = 0.0; Finite, "u", "value before";
        after: f64 = REQUIRED; Finite, "u", "value after";
    }
}
crate::param_table! {
    /// `type = "ramp"`: `offset + rate·max(0, t − start)`.
    pub struct RampParams ("ramp") {
        start: f64 = 0.0; Finite, "s", "start time";
        offset: f64 = 0.0; Finite, "u", "value before the start";
        rate: f64 = REQUIRED; Finite, "u/s", "slope";
    }
}
crate::param_table! {
    /// `type = "sine"`: `offset + amplitude·sin(omega t + phase)`.
    pub struct SineParams ("sine") {
        offset: f64 = 0.0; Finite, "u", "offset";
        amplitude: f64 = REQUIRED; Finite, "u", "amplitude";
        omega: f64 = REQUIRED; Finite, "rad/s", "angular frequency";
        phase: f64 = 0.0; Finite, "rad", "phase";
    }
}
crate::param_table! {
    /// `type = "point_to_point"`: quintic move `from` → `to` over `[start, start + duration]`.
    pub struct PointToPointParams ("point_to_point") {
        from: f64 = 0.0; Finite, "u", "start value";
        to: f64 = REQUIRED; Finite, "u", "end value";
        start: f64 = 0.0; Finite, "s", "start time";
        duration: f64 = REQUIRED; Positive, "s", "duration";
    }
}

/// A signal of time.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// `u = value`.
    Constant(f64),
    /// `u = before` for `t < at`, `after` from `at` on.
    Step {
        /// Switching time [s].
        at: f64,
        /// Value before.
        before: f64,
        /// Value from `at` on.
        after: f64,
    },
    /// `u = offset + rate·max(0, t − start)`.
    Ramp {
        /// Start time [s].
        start: f64,
        /// Offset.
        offset: f64,
        /// Slope [1/s].
        rate: f64,
    },
    /// `u = offset + amplitude·sin(ω t + phase)`.
    Sine {
        /// Offset.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Angular frequency [rad/s].
        omega: f64,
        /// Phase [rad].
        phase: f64,
    },
    /// `offset + Σ a_k sin(ω_k t + φ_k)` over `terms = [(a_k, ω_k, φ_k)]`.
    Multisine {
        /// Offset.
        offset: f64,
        /// `(amplitude, ω [rad/s], phase [rad])` of each term.
        terms: Vec<(f64, f64, f64)>,
    },
    /// `u_k` held from `t_k` until `t_{k+1}` (zero-order hold; times strictly increasing),
    /// `u_0` before the first sample.
    Zoh(Samples),
    /// Piecewise-linear through `(t_k, u_k)` (times strictly increasing), constant outside.
    Pwl(Samples),
    /// Smooth move from `from` to `to` over `[start, start + duration]` with the quintic
    /// `10τ³ − 15τ⁴ + 6τ⁵` (zero rate and acceleration at both ends).
    PointToPoint {
        /// Start value.
        from: f64,
        /// End value.
        to: f64,
        /// Start time [s].
        start: f64,
        /// Duration [s].
        duration: f64,
    },
}

impl Input {
    /// Check values against the signal's table (finite values, positive durations), PWL
    /// times strictly increasing.
    pub fn validate(&self) -> Result<(), ParamError> {
        match self {
            Input::Constant(v) => ConstantParams { value: *v }.check(),
            Input::Step { at, before, after } => {
                StepParams { at: *at, before: *before, after: *after }.check()
            }
            Input::Ramp { start, offset, rate } => {
                RampParams { start: *start, offset: *offset, rate: *rate }.check()
            }
            Input::Sine { offset, amplitude, omega, phase } => {
                SineParams { offset: *offset, amplitude: *amplitude, omega: *omega, phase: *phase }.check()
            }
            Input::PointToPoint { from, to, start, duration } => {
                PointToPointParams { from: *from, to: *to, start: *start, duration: *duration }.check()
            }
            Input::Multisine { offset, terms } => {
                if terms.is_empty() {
                    return Err(ParamError::WrongLength { model: "multisine input", expected: 1, got: 0 });
                }
                ConstantParams { value: *offset }.check()?;
                for &(amplitude, omega, phase) in terms {
                    SineParams { offset: 0.0, amplitude, omega, phase }.check()?;
                }
                Ok(())
            }
            Input::Pwl(pts) | Input::Zoh(pts) => {
                if pts.is_empty() {
                    return Err(ParamError::WrongLength { model: "pwl input", expected: 1, got: 0 });
                }
                let fin = |name: &str, v: f64| {
                    if v.is_finite() {
                        Ok(())
                    } else {
                        Err(ParamError::OutOfRange {
                            name: name.into(),
                            value: v,
                            allowed: "finite".into(),
                            unit: "-",
                        })
                    }
                };
                for (k, (t, u)) in pts.iter().enumerate() {
                    fin("points.t", *t)?;
                    fin("points.u", *u)?;
                    if k > 0 && *t <= pts[k - 1].0 {
                        return Err(ParamError::Relation {
                            name: format!("points[{k}].t"),
                            value: *t,
                            relation: "times strictly increasing".into(),
                            bound: pts[k - 1].0,
                        });
                    }
                }
                Ok(())
            }
        }
    }

    /// `u(t)` (the periodic inputs without their derivatives' extra `sin`/`cos`; the same
    /// expressions as [`Input::eval`], so the same bits).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Input::Constant(v) => *v,
            Input::Sine { offset, amplitude, omega, phase } => offset + amplitude * (omega * t + phase).sin(),
            Input::Multisine { offset, terms } => {
                terms.iter().fold(*offset, |u, &(a, w, p)| u + a * (w * t + p).sin())
            }
            _ => self.eval(t).0,
        }
    }

    /// `(u, u̇, ü)` at `t` (one-sided at breakpoints: the values from `t` on).
    #[inline(always)]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Input::Constant(v) => (*v, 0.0, 0.0),
            Input::Step { at, before, after } => (if t < *at { *before } else { *after }, 0.0, 0.0),
            Input::Ramp { start, offset, rate } => {
                if t < *start {
                    (*offset, 0.0, 0.0)
                } else {
                    (offset + rate * (t - start), *rate, 0.0)
                }
            }
            Input::Sine { offset, amplitude, omega, phase } => {
                let a = omega * t + phase;
                (
                    offset + amplitude * a.sin(),
                    amplitude * omega * a.cos(),
                    -amplitude * omega * omega * a.sin(),
                )
            }
            Input::Multisine { offset, terms } => {
                terms.iter().fold((*offset, 0.0, 0.0), |(u, du, ddu), &(a, w, p)| {
                    let (s, c) = (w * t + p).sin_cos();
                    (u + a * s, du + a * w * c, ddu - a * w * w * s)
                })
            }
            Input::Zoh(pts) => (pts[pts.after(t).saturating_sub(1)].1, 0.0, 0.0),
            Input::Pwl(pts) => {
                let k = pts.after(t);
                if k == 0 {
                    (pts[0].1, 0.0, 0.0)
                } else if k == pts.len() {
                    (pts[k - 1].1, 0.0, 0.0)
                } else {
                    let ((t0, u0), (t1, u1)) = (pts[k - 1], pts[k]);
                    let slope = (u1 - u0) / (t1 - t0);
                    (u0 + slope * (t - t0), slope, 0.0)
                }
            }
            Input::PointToPoint { from, to, start, duration } => {
                let tau = ((t - start) / duration).clamp(0.0, 1.0);
                let d = to - from;
                let inside = t > *start && t < start + duration;
                let p = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
                let dp = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration;
                let ddp = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau) / (duration * duration);
                (from + d * p, if inside { d * dp } else { 0.0 }, if inside { d * ddp } else { 0.0 })
            }
        }
    }

    /// Third derivative at `t` (one-sided at breakpoints), for laws that differentiate the
    /// reference acceleration (the PID's sliding along its output limit).
    pub fn jerk(&self, t: f64) -> f64 {
        match self {
            Input::Sine { amplitude, omega, phase, .. } => {
                -amplitude * omega.powi(3) * (omega * t + phase).cos()
            }
            Input::Multisine { terms, .. } => {
                terms.iter().map(|&(a, w, p)| -a * w.powi(3) * (w * t + p).cos()).sum()
            }
            Input::PointToPoint { from, to, start, duration } if t > *start && t < start + duration => {
                let tau = (t - start) / duration;
                (to - from) * (60.0 - 360.0 * tau + 360.0 * tau * tau) / duration.powi(3)
            }
            _ => 0.0,
        }
    }

    /// Largest step that resolves the signal: 1/16 of a sine period, unbounded otherwise
    /// (the other shapes are polynomial between their breakpoints).
    pub fn max_step(&self) -> f64 {
        match self {
            Input::Sine { omega, amplitude, .. } if *omega != 0.0 && *amplitude != 0.0 => {
                2.0 * std::f64::consts::PI / omega.abs() / 16.0
            }
            Input::Multisine { terms, .. } => terms
                .iter()
                .filter(|t| t.0 != 0.0 && t.1 != 0.0)
                .map(|t| 2.0 * std::f64::consts::PI / t.1.abs() / 16.0)
                .fold(f64::INFINITY, f64::min),
            _ => f64::INFINITY,
        }
    }

    /// The first breakpoint after `t` (for a sampled signal through its cursor, see
    /// [`Samples::after`]: a measured velocity of 10^5 points is looked up once per step).
    pub fn next_breakpoint(&self, t: f64) -> Option<f64> {
        match self {
            Input::Pwl(pts) | Input::Zoh(pts) => pts.get(pts.after(t)).map(|p| p.0),
            _ => self.breakpoints().into_iter().find(|&b| b > t),
        }
    }

    /// Instants where the signal or a derivative jumps, in increasing order.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Input::Step { at, .. } => vec![*at],
            Input::Ramp { start, .. } => vec![*start],
            Input::Pwl(pts) | Input::Zoh(pts) => pts.iter().map(|p| p.0).collect(),
            Input::PointToPoint { start, duration, .. } => vec![*start, start + duration],
            _ => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Input;
    #[test]
    fn derivatives_match_finite_differences() {
        let signals = [
            Input::Sine { offset: 0.3, amplitude: 2.0, omega: 3.0, phase: 0.4 },
            Input::PointToPoint { from: -1.0, to: 2.0, start: 0.5, duration: 2.0 },
            Input::Ramp { start: 0.2, offset: 1.0, rate: -0.7 },
            Input::Pwl(vec![(0.0, 0.0), (1.0, 2.0), (3.0, -1.0)].into()),
            Input::Multisine { offset: 0.1, terms: vec![(1.2, 0.5, 0.0), (0.3, 3.1, 0.7)] },
        ];
        for s in &signals {
            for t in [0.7, 1.3, 2.2] {
                let h = 1e-6;
                let (u, du, ddu) = s.eval(t);
                let (up, dup, _) = s.eval(t + h);
                let (um, dum, _) = s.eval(t - h);
                assert!(((up - um) / (2.0 * h) - du).abs() < 1e-6, "{s:?} at {t}");
                assert!(((dup - dum) / (2.0 * h) - ddu).abs() < 1e-5, "{s:?} at {t}");
                assert!(u.is_finite());
            }
        }
        let p = Input::PointToPoint { from: -1.0, to: 2.0, start: 0.5, duration: 2.0 };
        assert_eq!(p.eval(0.0), (-1.0, 0.0, 0.0));
        assert_eq!(p.eval(3.0), (2.0, 0.0, 0.0));
    }
}
