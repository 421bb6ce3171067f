//! Applied inputs `u(t)` [N or N·m] and their breakpoints (where the simulator must land).

use crate::core::ParamError;

/// An applied force/torque as a function of time.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// `u = value`.
    Constant(f64),
    /// `u = before` for `t < at`, `after` from `at` on.
    Step { at: f64, before: f64, after: f64 },
    /// `u = offset + rate·max(0, t − start)`.
    Ramp { start: f64, offset: f64, rate: f64 },
    /// `u = offset + amplitude·sin(ω t + phase)`.
    Sine { offset: f64, amplitude: f64, omega: f64, phase: f64 },
    /// Piecewise-linear through `(t_k, u_k)` (times strictly increasing), constant outside.
    Pwl(Vec<(f64, f64)>),
}

impl Input {
    /// Check values are finite and PWL times increase.
    pub fn validate(&self) -> Result<(), ParamError> {
        let bad = |name: &str, value: f64| ParamError::OutOfRange {
            name: name.into(),
            value,
            allowed: "finite".into(),
            unit: "-",
        };
        let fin = |name: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(bad(name, v))
            }
        };
        match self {
            Input::Constant(v) => fin("value", *v),
            Input::Step { at, before, after } => {
                fin("at", *at).and(fin("before", *before)).and(fin("after", *after))
            }
            Input::Ramp { start, offset, rate } => {
                fin("start", *start).and(fin("offset", *offset)).and(fin("rate", *rate))
            }
            Input::Sine { offset, amplitude, omega, phase } => fin("offset", *offset)
                .and(fin("amplitude", *amplitude))
                .and(fin("omega", *omega))
                .and(fin("phase", *phase)),
            Input::Pwl(pts) => {
                if pts.is_empty() {
                    return Err(ParamError::WrongLength { model: "pwl input", expected: 1, got: 0 });
                }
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

    /// `u(t)`.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Input::Constant(v) => *v,
            Input::Step { at, before, after } => {
                if t < *at {
                    *before
                } else {
                    *after
                }
            }
            Input::Ramp { start, offset, rate } => offset + rate * (t - start).max(0.0),
            Input::Sine { offset, amplitude, omega, phase } => offset + amplitude * (omega * t + phase).sin(),
            Input::Pwl(pts) => {
                let k = pts.partition_point(|p| p.0 <= t);
                if k == 0 {
                    pts[0].1
                } else if k == pts.len() {
                    pts[k - 1].1
                } else {
                    let ((t0, u0), (t1, u1)) = (pts[k - 1], pts[k]);
                    u0 + (u1 - u0) * (t - t0) / (t1 - t0)
                }
            }
        }
    }

    /// Largest step that resolves the input: 1/16 of a sine period, unbounded otherwise
    /// (ramps and PWL segments are linear between their breakpoints).
    pub fn max_step(&self) -> f64 {
        match self {
            Input::Sine { omega, amplitude, .. } if *omega != 0.0 && *amplitude != 0.0 => {
                2.0 * std::f64::consts::PI / omega.abs() / 16.0
            }
            _ => f64::INFINITY,
        }
    }

    /// Instants where `u` or its slope jumps, in increasing order.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Input::Step { at, .. } => vec![*at],
            Input::Ramp { start, .. } => vec![*start],
            Input::Pwl(pts) => pts.iter().map(|p| p.0).collect(),
            _ => Vec::new(),
        }
    }
}
