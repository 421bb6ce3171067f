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
//! against the general simulator in `tests/all/sampled_map.rs`.
//!
//! Asymmetric dry friction (the dissertation's Fig. 4.1): with `f_neg = Some(F⁻)` the level
//! is `F⁺ = f` while sliding forwards and `F⁻` backwards, `m ẍ + c ẋ + F⁺` for `ẋ > 0`,
//! `m ẍ + c ẋ − F⁻` for `ẋ < 0`, and the contact sticks while `−F⁻ ≤ u_j ≤ F⁺` (static =
//! kinetic levels again); the rest set is `−F⁺/kp ≤ x ≤ F⁻/kp`. Writing the law as
//! `h sgn ẋ + δ`, `h = (F⁺ + F⁻)/2`, `δ = (F⁺ − F⁻)/2`, the stick condition is `|u − δ| ≤ h`:
//! under P/PD control the constant `δ` only moves the origin to `x* = −δ/kp`, so the loop is
//! the symmetric loop of level `h` about `x*` (tested sample for sample), and the critical
//! amplitudes from rest in the two directions differ by `(F⁺ − F⁻)/kp`.

use crate::core::ParamError;

mod loops;

/// The sampled drive. Units: `m` [kg], `c` [N·s/m], `f` [N], `kp` [N/m], `kd` [N·s/m], `ts` [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledDrive {
    /// Mass `m` [kg].
    pub m: f64,
    /// Viscous damping `c` [N·s/m].
    pub c: f64,
    /// Dry friction level `F` [N] (`F⁺`, forwards, when `f_neg` is given).
    pub f: f64,
    /// Dry friction level for backward sliding `F⁻` [N]; `None`: the same as `f`.
    pub f_neg: Option<f64>,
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
        if let Some(n) = self.f_neg {
            check("f_neg", n, false)?;
        }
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

    /// Exact motion over one sample interval from `(x, v)` under the held force `u`.
    #[inline]
    pub fn interval(&self, x: f64, v: f64, u: f64) -> (f64, f64, Interval) {
        let k = Consts::of(self);
        match (self.c > 0.0, self.asymmetric()) {
            (true, false) => k.interval::<true, false>(x, v, u),
            (true, true) => k.interval::<true, true>(x, v, u),
            (false, false) => k.interval::<false, false>(x, v, u),
            (false, true) => k.interval::<false, true>(x, v, u),
        }
    }

    /// The backward level `F⁻` [N] (`f` when symmetric).
    #[inline]
    pub fn f_backward(&self) -> f64 {
        self.f_neg.unwrap_or(self.f)
    }

    /// Whether the two levels differ.
    #[inline]
    pub fn asymmetric(&self) -> bool {
        self.f_backward() != self.f
    }

    /// Whether a held force `u` [N] keeps the contact stuck: `−F⁻ ≤ u ≤ F⁺`.
    #[inline]
    pub fn holds(&self, u: f64) -> bool {
        u <= self.f && u >= -self.f_backward()
    }

    /// The rest set `[−F⁺/kp, F⁻/kp]` [m] of the P loop (infinite for `kp = 0`).
    pub fn rest_band(&self) -> (f64, f64) {
        (-self.f / self.kp, self.f_backward() / self.kp)
    }

    /// Control force computed from a sample.
    #[inline]
    pub fn control(&self, x: f64, v: f64) -> f64 {
        -self.kp * x - self.kd * v
    }

    /// One sample period of the closed loop (the drive's constants are prepared per call:
    /// for many samples use [`SampledDrive::iterate`]).
    #[inline]
    pub fn step(&self, s: &mut MapState) -> Interval {
        let mut info = Interval::default();
        self.iterate(s, 1, |_, _, i| {
            info = i;
            true
        });
        info
    }

    /// Up to `n` sample periods of the closed loop from `s`; after each, `visit(k, state,
    /// interval)` (`k` from 0) says whether to go on. Returns the periods taken.
    ///
    /// The branches on damping (`c > 0`: exponential intervals, else parabolic), delay and
    /// derivative gain are taken once here, not per sample: each case is its own loop with
    /// the drive's constants precomputed (the same arithmetic as [`SampledDrive::interval`],
    /// so results are bit-identical however the map is stepped).
    #[inline]
    pub fn iterate(
        &self,
        s: &mut MapState,
        n: usize,
        visit: impl FnMut(usize, MapState, Interval) -> bool,
    ) -> usize {
        let k = Consts::of(self);
        if self.asymmetric() {
            k.dispatch::<true>(self, s, n, visit)
        } else {
            k.dispatch::<false>(self, s, n, visit)
        }
    }

    /// Whether the loop rests for good: stuck, and every force it will apply from here on is
    /// inside the friction bound (the position no longer changes, so neither do they).
    #[inline]
    pub fn settled(&self, s: &MapState) -> bool {
        s.v == 0.0 && self.holds(self.control(s.x, 0.0)) && (self.delay == 0 || self.holds(s.pending))
    }

    /// States at the first `n + 1` sample instants from `(x0, v0)`.
    pub fn simulate(&self, x0: f64, v0: f64, n: usize) -> Vec<MapState> {
        let mut s = MapState { x: x0, v: v0, pending: 0.0 };
        let mut out = Vec::with_capacity(n + 1);
        out.push(s);
        self.iterate(&mut s, n, |_, st, _| {
            out.push(st);
            true
        });
        out
    }
}

/// `g(z) = (z − 1 + e^{−z})/z²` for `z ≥ 0` (`g(0) = 1/2`): by its series below 0.1 (nine
/// terms, truncation < 1e-16 relative), else in closed form (cancellation costs at most one
/// digit there).
fn g(z: f64) -> f64 {
    if z < 0.1 {
        // Σ_k (−z)^k/(k+2)!, k = 0..8, by Horner
        const C: [f64; 9] = [
            1.0 / 2.0,
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 120.0,
            1.0 / 720.0,
            1.0 / 5040.0,
            1.0 / 40320.0,
            1.0 / 362880.0,
            1.0 / 3628800.0,
        ];
        C.iter().rev().fold(0.0, |acc, c| acc * -z + c)
    } else {
        (z + (-z).exp_m1()) / (z * z)
    }
}

/// The drive's constants, computed once per run of the map rather than once per sample.
#[derive(Debug, Clone, Copy)]
struct Consts {
    m: f64,
    c: f64,
    f: f64,
    /// The backward level `F⁻` (equal to `f` when symmetric).
    f_neg: f64,
    kp: f64,
    kd: f64,
    ts: f64,
    /// `c/m` [1/s] (unused when `c = 0`).
    lam: f64,
    /// `m/c` [s] (unused when `c = 0`).
    m_over_c: f64,
    /// `1/c` [m/(N·s)] (unused when `c = 0`).
    inv_c: f64,
    /// `1/m` [1/kg].
    inv_m: f64,
    /// `1/(2m)` [1/kg].
    inv_two_m: f64,
    /// `(1 + 1e-9)·ts/m` (undamped) or `(1 + 1e-9)(e^{c ts/m} − 1)/c` (damped): the bound of
    /// [`Consts::zero_within_ts`] on `|v|/|a|`.
    zero_reach: f64,
    /// The whole sample period as a [`Span`].
    full: Span,
}

/// A stretch of time `t` with the factors of the closed-form motion that depend only on `t`:
/// computed once for the whole period `ts` (most intervals), per piece after a velocity zero.
#[derive(Debug, Clone, Copy, Default)]
struct Span {
    /// Length [s].
    t: f64,
    /// `1 − e^{−c t/m}` (damped).
    one_minus_e: f64,
    /// `(1 − e^{−c t/m}) m/c` [s] (damped).
    ome_lam: f64,
    /// `(1 − e^{−c t/m})/c` [s/kg] (damped).
    ome_c: f64,
    /// `t² g(c t/m)/m`, `g(z) = (z − 1 + e^{−z})/z²` [s²/kg] (damped).
    tt_g_m: f64,
    /// `−t/m` [s/kg] (undamped; negated, see [`Consts::advance`]).
    neg_t_m: f64,
    /// `t²/2m` [s²/kg] (undamped).
    tt_2m: f64,
}

impl Consts {
    fn of(d: &SampledDrive) -> Consts {
        let mut k = Consts {
            m: d.m,
            c: d.c,
            f: d.f,
            f_neg: d.f_backward(),
            kp: d.kp,
            kd: d.kd,
            ts: d.ts,
            lam: d.c / d.m,
            m_over_c: d.m / d.c,
            inv_c: 1.0 / d.c,
            inv_m: 1.0 / d.m,
            inv_two_m: 0.5 / d.m,
            zero_reach: (1.0 + 1e-9) * if d.c > 0.0 { (d.c / d.m * d.ts).exp_m1() / d.c } else { d.ts / d.m },
            full: Span::default(),
        };
        k.full = k.span(d.ts);
        k
    }

    /// The factors of a stretch of length `t`.
    #[inline(always)]
    fn span(&self, t: f64) -> Span {
        let z = self.lam * t;
        let one_minus_e = -(-z).exp_m1();
        Span {
            t,
            one_minus_e,
            ome_lam: one_minus_e * self.m_over_c,
            ome_c: one_minus_e * self.inv_c,
            tt_g_m: t * t * g(z) * self.inv_m,
            neg_t_m: -(t * self.inv_m),
            tt_2m: t * t * self.inv_two_m,
        }
    }

    /// Exact motion over `t` with constant net force `a` (no velocity zero inside): for
    /// `DAMPED` the exponential, else the parabola. Divisions by the drive's constants are
    /// multiplications by their reciprocals: they sit on the loop-carried dependency chain
    /// (x_{k+1} depends on them), so a division's latency would set the map's speed.
    /// The factors that depend on the time only come precomputed in `p` (for the whole
    /// period, once per drive: no `exp_m1` per sample while sliding through).
    #[inline(always)]
    fn advance<const DAMPED: bool>(&self, x: f64, v: f64, a: f64, p: &Span) -> (f64, f64) {
        if DAMPED {
            // x + (a/c) t + (v − a/c)(1 − e^{−λt})/λ and v e^{−λt} + (a/c)(1 − e^{−λt}),
            // rearranged so that no two large terms cancel: with the terminal velocity a/c
            // written out, small λt lost log10(1/λt) digits of the position (3.7e-8
            // relative from rest at λt = 5e-5) and |a/c|/|v| of the velocity
            (x + v * p.ome_lam + a * p.tt_g_m, v * (1.0 - p.one_minus_e) + a * p.ome_c)
        } else {
            // x + v t + a (t²/2m) with t²/2m precomputed: from `a` one multiply-add to the
            // next position (x + v t waits off the chain), the arithmetic of the C reference
            // (bench/sampled_map.c: the checksums agree bit for bit). With t²/2m formed in
            // the loop LLVM packed the two updates into one two-lane multiply-add and
            // unpacked it on the chain; `x + t (v + a t/2m)`, used until 2026-12-21, ran at
            // the same speed as this form
            (x + v * p.t + a * p.tt_2m, v - a * p.neg_t_m)
        }
    }

    /// Whether a velocity zero under net force `a` may lie within one sample period: none
    /// while accelerating or coasting; `tz < ts` is `|v| < |a| ts/m` (undamped) or
    /// `|v| < |a| (e^{c ts/m} − 1)/c` (damped), tested with a relative margin of 1e-9 so that
    /// every zero near the end of the interval is still computed exactly (the test only skips
    /// zeros that lie beyond the interval; its rounding cannot change a result). Saves the
    /// division (and the logarithm) on the intervals that slide through. One product against
    /// `|v|`, not two: LLVM packed `(m|v|, ts|a|)` into one two-lane multiply with shuffles
    /// around it.
    #[inline(always)]
    fn zero_may_lie_within_ts(&self, v: f64, a: f64) -> bool {
        v * a < 0.0 && v.abs() <= a.abs() * self.zero_reach
    }

    /// Exact motion over one sample interval from `(x, v)` under the held force `u`: while
    /// sliding, at most one velocity zero (the net force is constant, so a decelerating slide
    /// stops at most once); from rest (given, or after that zero) the contact sticks for the
    /// rest of the interval if `|u| ≤ F`, else slides in the direction of `u` without a
    /// further zero. Written as branches, not a loop over pieces: the "moving?" test is then
    /// a predicted branch rather than a select on the loop-carried chain. The friction force
    /// `F sgn(v)` is `F.copysign(v)`: branch-free (the sign flips at every reversal, where a
    /// branch mispredicts) and one bit operation on the chain instead of a multiply.
    #[inline(always)]
    fn interval<const DAMPED: bool, const ASYM: bool>(&self, x: f64, v: f64, u: f64) -> (f64, f64, Interval) {
        let mut info = Interval { u, ..Interval::default() };
        if v != 0.0 {
            let a = u - self.dry::<ASYM>(v);
            let (xn, vn) = if self.zero_may_lie_within_ts(v, a) {
                self.through_a_zero::<DAMPED, ASYM>(x, v, a, u, &mut info)
            } else {
                self.advance::<DAMPED>(x, v, a, &self.full)
            };
            return (xn, vn, info);
        }
        let (xn, vn) = self.rest_of_interval::<DAMPED, ASYM>(x, u, &self.full, &mut info);
        (xn, vn, info)
    }

    /// [`Consts::interval`] where a velocity zero may lie inside: its time `tz`, and if it
    /// does, the motion to it and [`Consts::rest_of_interval`] for the rest (`info` says so). Out of
    /// line and cold (a zero falls in ~1 of 60 intervals of a slide): its `ln_1p`, `exp_m1`
    /// and `g` calls, inlined into the sample loop, made LLVM keep the net force of every
    /// interval in a stack slot (a store and reload on the loop-carried chain: +28 % per
    /// undamped step). Two values back in registers, the flags through `info`: a returned
    /// triple came back through memory, and LLVM then packed `(x, v)` into one vector
    /// register on every path (+70 % per mostly stuck step).
    #[cold]
    #[inline(never)]
    fn through_a_zero<const DAMPED: bool, const ASYM: bool>(
        &self,
        x: f64,
        v: f64,
        a: f64,
        u: f64,
        info: &mut Interval,
    ) -> (f64, f64) {
        let tz = if DAMPED { self.m_over_c * (-self.c * v / a).ln_1p() } else { -self.m * v / a };
        // beyond the interval (or NaN): no zero inside after all
        if tz.is_nan() || tz >= self.ts {
            return self.advance::<DAMPED>(x, v, a, &self.full);
        }
        info.zeros = 1;
        let x = self.advance::<DAMPED>(x, v, a, &self.span(tz)).0;
        self.rest_of_interval::<DAMPED, ASYM>(x, u, &self.span(self.ts - tz), info)
    }

    /// The rest of an interval (`rest`) from rest at `x` under `u`: stuck if `u` lies inside
    /// the friction levels (`info.stuck`), else sliding in its direction without a further zero.
    #[inline(always)]
    fn rest_of_interval<const DAMPED: bool, const ASYM: bool>(
        &self,
        x: f64,
        u: f64,
        rest: &Span,
        info: &mut Interval,
    ) -> (f64, f64) {
        if self.holds::<ASYM>(u) {
            info.stuck = true;
            return (x, 0.0);
        }
        self.break_away::<DAMPED, ASYM>(x, u, rest)
    }

    /// Whether the held force `u` keeps a contact at rest stuck.
    #[inline(always)]
    fn holds<const ASYM: bool>(&self, u: f64) -> bool {
        if ASYM {
            u <= self.f && u >= -self.f_neg
        } else {
            u.abs() <= self.f
        }
    }

    /// The slide from rest at `x` under a force `u` beyond the friction levels, over `rest`.
    #[inline(always)]
    fn break_away<const DAMPED: bool, const ASYM: bool>(&self, x: f64, u: f64, rest: &Span) -> (f64, f64) {
        self.advance::<DAMPED>(x, 0.0, u - self.dry::<ASYM>(u), rest)
    }

    /// [`Consts::break_away`] out of line and cold, for the loop over intervals at rest (one
    /// break-away ends each run of it). Why: inlined, LLVM formed its two updates as one
    /// two-lane operation and then carried `(x, v)` packed in one register through the
    /// stuck intervals too, a pack and unpack on the loop-carried chain (the mostly stuck
    /// map at 0.6× its speed).
    #[cold]
    #[inline(never)]
    fn break_away_cold<const DAMPED: bool, const ASYM: bool>(&self, x: f64, u: f64) -> (f64, f64) {
        self.break_away::<DAMPED, ASYM>(x, u, &self.full)
    }

    /// The kinetic friction force for motion in the direction of `s` (`s ≠ 0`): `F sgn s`,
    /// or with `ASYM` `F⁺` forwards and `−F⁻` backwards (a select, not a branch).
    #[inline(always)]
    fn dry<const ASYM: bool>(&self, s: f64) -> f64 {
        if ASYM {
            if s > 0.0 {
                self.f
            } else {
                -self.f_neg
            }
        } else {
            self.f.copysign(s)
        }
    }
}
