//! Exact piecewise-analytic simulation of sampled-data position control with dry friction
//! (the dissertation, seeds/001; Budai, Kovács, Kövecses, Stépán, Nonlinear Dyn. 2017/2019):
//!
//! `m ẍ + c ẋ + F sgn(ẋ) = u_j` on `[t_j, t_j + ts)`, `u_j = −kp x(t_{j−d}) − kd ẋ(t_{j−d})`
//! (zero-order hold, computation delay `d` ∈ {0, 1} samples, zeros before the first).
//!
//! Between velocity zeros the motion has the net constant force `a = u − F s`, `s = sgn ẋ`:
//! for `c > 0`, `ẋ(t) = a/c + (ẋ0 − a/c) e^{−ct/m}` and
//! `x(t) = x0 + (a/c) t + (ẋ0 − a/c)(1 − e^{−ct/m}) m/c`; for `c = 0` the parabola. A velocity
//! zero inside an interval is located in closed form, `t* = (m/c) ln(1 − c ẋ0/a)` (or
//! `−m ẋ0/a`), the interval is split there, and at `ẋ = 0` the contact sticks for the rest of
//! the interval if `|u_j| ≤ F` (static = kinetic level, as in the dissertation), else it
//! slips in the direction of `u_j`. The map is exact to rounding; it is cross-checked
//! against the general simulator in `tests/sampled_map.rs`.

use crate::core::ParamError;

/// The sampled drive. Units: `m` [kg], `c` [N·s/m], `f` [N], `kp` [N/m], `kd` [N·s/m], `ts` [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledDrive {
    /// Mass `m` [kg].
    pub m: f64,
    /// Viscous damping `c` [N·s/m].
    pub c: f64,
    /// Dry friction level `F` [N].
    pub f: f64,
    /// Proportional gain `kp` [N/m].
    pub kp: f64,
    /// Derivative gain `kd` [N·s/m] (0: P control).
    pub kd: f64,
    /// Sample period `ts` [s].
    pub ts: f64,
    /// Computation delay in samples (0 or 1).
    pub delay: u8,
}

/// State of the map at a sample instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MapState {
    /// Position [m].
    pub x: f64,
    /// Velocity [m/s].
    pub v: f64,
    /// Control force computed at the previous sample, applied next (delay 1) [N].
    pub pending: f64,
}

/// What happened inside one sample interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Interval {
    /// Control force held over the interval [N].
    pub u: f64,
    /// Velocity zeros inside the interval (reversals or a stop).
    pub zeros: u8,
    /// Whether the contact ends the interval stuck.
    pub stuck: bool,
}

fn check(name: &str, v: f64, positive: bool) -> Result<(), ParamError> {
    let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
    if ok {
        Ok(())
    } else {
        let allowed = if positive { "(0, inf)" } else { "[0, inf)" };
        Err(ParamError::OutOfRange { name: name.into(), value: v, allowed: allowed.into(), unit: "-" })
    }
}

impl SampledDrive {
    /// Check every parameter.
    pub fn validate(&self) -> Result<(), ParamError> {
        check("m", self.m, true)?;
        check("c", self.c, false)?;
        check("f", self.f, false)?;
        check("kp", self.kp, false)?;
        check("kd", self.kd, false)?;
        check("ts", self.ts, true)?;
        if self.delay > 1 {
            return Err(ParamError::OutOfRange {
                name: "delay".into(),
                value: self.delay as f64,
                allowed: "{0, 1}".into(),
                unit: "samples",
            });
        }
        Ok(())
    }

    /// Exact motion over `t` with constant net force `a` (no velocity zero inside).
    #[inline]
    fn advance(&self, x: f64, v: f64, a: f64, t: f64) -> (f64, f64) {
        if self.c > 0.0 {
            let lam = self.c / self.m;
            let vinf = a / self.c;
            let one_minus_e = -(-lam * t).exp_m1();
            (x + vinf * t + (v - vinf) * one_minus_e / lam, vinf + (v - vinf) * (1.0 - one_minus_e))
        } else {
            (x + v * t + a * t * t / (2.0 * self.m), v + a * t / self.m)
        }
    }

    /// Time until the velocity reaches zero under net force `a`, if it does.
    #[inline]
    fn zero_time(&self, v: f64, a: f64) -> Option<f64> {
        if v * a >= 0.0 {
            return None; // accelerating or coasting: no zero
        }
        Some(if self.c > 0.0 { (self.m / self.c) * (-self.c * v / a).ln_1p() } else { -self.m * v / a })
    }

    /// Exact motion over one sample interval from `(x, v)` under the held force `u`.
    #[inline]
    pub fn interval(&self, mut x: f64, mut v: f64, u: f64) -> (f64, f64, Interval) {
        let mut rem = self.ts;
        let mut info = Interval { u, ..Interval::default() };
        // At most: one zero while decelerating, then a slip that cannot reverse (u is constant).
        for _ in 0..4 {
            if rem <= 0.0 {
                break;
            }
            let s = if v == 0.0 {
                if u.abs() <= self.f {
                    info.stuck = true;
                    return (x, 0.0, info);
                }
                u.signum()
            } else {
                v.signum()
            };
            let a = u - self.f * s;
            match self.zero_time(v, a) {
                Some(tz) if tz < rem => {
                    let (xn, _) = self.advance(x, v, a, tz);
                    x = xn;
                    v = 0.0;
                    rem -= tz;
                    info.zeros += 1;
                }
                _ => {
                    let (xn, vn) = self.advance(x, v, a, rem);
                    return (xn, vn, info);
                }
            }
        }
        info.stuck = v == 0.0 && u.abs() <= self.f;
        (x, v, info)
    }

    /// Control force computed from a sample.
    #[inline]
    pub fn control(&self, x: f64, v: f64) -> f64 {
        -self.kp * x - self.kd * v
    }

    /// One sample period of the closed loop.
    #[inline]
    pub fn step(&self, s: &mut MapState) -> Interval {
        let now = self.control(s.x, s.v);
        let u = if self.delay == 0 { now } else { std::mem::replace(&mut s.pending, now) };
        let (x, v, info) = self.interval(s.x, s.v, u);
        s.x = x;
        s.v = v;
        info
    }

    /// Whether the loop rests for good: stuck, and every force it will apply from here on is
    /// inside the friction bound (the position no longer changes, so neither do they).
    #[inline]
    pub fn settled(&self, s: &MapState) -> bool {
        s.v == 0.0 && self.control(s.x, 0.0).abs() <= self.f && (self.delay == 0 || s.pending.abs() <= self.f)
    }

    /// States at the first `n + 1` sample instants from `(x0, v0)`.
    pub fn simulate(&self, x0: f64, v0: f64, n: usize) -> Vec<MapState> {
        let mut s = MapState { x: x0, v: v0, pending: 0.0 };
        let mut out = Vec::with_capacity(n + 1);
        out.push(s);
        for _ in 0..n {
            self.step(&mut s);
            out.push(s);
        }
        out
    }
}
