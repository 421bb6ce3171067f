//! The sample loops of [`SampledDrive::iterate`]: one monomorphised loop per case of damping,
//! delay, derivative gain and friction law, and within it one loop per run of intervals that
//! start sliding forwards, backwards or at rest.

use super::{Consts, Interval, MapState, SampledDrive};

impl Consts {
    /// [`SampledDrive::iterate`]'s choice of loop for one friction law.
    #[inline(always)]
    pub(super) fn dispatch<const ASYM: bool>(
        &self,
        d: &SampledDrive,
        s: &mut MapState,
        n: usize,
        visit: impl FnMut(usize, MapState, Interval) -> bool,
    ) -> usize {
        match (d.c > 0.0, d.delay != 0, d.kd != 0.0) {
            (true, false, false) => self.run::<true, false, false, ASYM>(s, n, visit),
            (true, false, true) => self.run::<true, false, true, ASYM>(s, n, visit),
            (true, true, false) => self.run::<true, true, false, ASYM>(s, n, visit),
            (true, true, true) => self.run::<true, true, true, ASYM>(s, n, visit),
            (false, false, false) => self.run::<false, false, false, ASYM>(s, n, visit),
            (false, false, true) => self.run::<false, false, true, ASYM>(s, n, visit),
            (false, true, false) => self.run::<false, true, false, ASYM>(s, n, visit),
            (false, true, true) => self.run::<false, true, true, ASYM>(s, n, visit),
        }
    }

    /// The sample loop of one case of [`SampledDrive::iterate`]: runs of intervals that
    /// start sliding forwards, backwards or at rest each in a loop of their own
    /// ([`Consts::slide`], [`Consts::rest`]); a non-finite velocity one interval at a time
    /// through [`Consts::interval`].
    #[inline(always)]
    fn run<const DAMPED: bool, const DELAY: bool, const KD: bool, const ASYM: bool>(
        &self,
        s: &mut MapState,
        n: usize,
        mut visit: impl FnMut(usize, MapState, Interval) -> bool,
    ) -> usize {
        // a local copy, so that the state lives in registers rather than behind `s`
        let mut st = *s;
        let mut k = 0;
        while k < n {
            let go_on = if st.v > 0.0 {
                self.slide::<true, DAMPED, DELAY, KD, ASYM>(&mut st, &mut k, n, &mut visit)
            } else if st.v < 0.0 {
                self.slide::<false, DAMPED, DELAY, KD, ASYM>(&mut st, &mut k, n, &mut visit)
            } else if st.v == 0.0 {
                self.rest::<DAMPED, DELAY, KD, ASYM>(&mut st, &mut k, n, &mut visit)
            } else {
                let u = self.force::<DELAY, KD>(&mut st);
                let (x, v, info) = self.interval::<DAMPED, ASYM>(st.x, st.v, u);
                st.x = x;
                st.v = v;
                k += 1;
                visit(k - 1, st, info)
            };
            if !go_on {
                break;
            }
        }
        *s = st;
        k
    }

    /// Intervals that start at rest (`st.v == 0`), for as long as they do: stuck, up to the
    /// break-away that ends the run. The loop tests neither the velocity (zero throughout)
    /// nor a second condition after a stuck interval: with them, the four-branch loop ran
    /// at 0.72× or 1.28× C's time per mostly stuck step depending only on where the linker
    /// happened to place it (the same instructions 0xa0 bytes apart).
    #[inline(always)]
    fn rest<const DAMPED: bool, const DELAY: bool, const KD: bool, const ASYM: bool>(
        &self,
        st: &mut MapState,
        k: &mut usize,
        n: usize,
        visit: &mut impl FnMut(usize, MapState, Interval) -> bool,
    ) -> bool {
        // locals, written back on leaving (in registers, not behind the references);
        // a −0 start leaves as +0, as through `interval`
        let (mut s, mut j) = (MapState { v: 0.0, ..*st }, *k);
        let mut go_on = true;
        while j < n {
            let u = self.force::<DELAY, KD>(&mut s);
            j += 1;
            if !self.holds::<ASYM>(u) {
                (s.x, s.v) = self.break_away_cold::<DAMPED, ASYM>(s.x, u);
                go_on = visit(j - 1, s, Interval { u, ..Interval::default() });
                break;
            }
            if !visit(j - 1, s, Interval { u, stuck: true, ..Interval::default() }) {
                go_on = false;
                break;
            }
        }
        (*st, *k) = (s, j);
        go_on
    }

    /// The held force of the next interval from the state at its start (and, with `DELAY`,
    /// the one computed a sample earlier, which it replaces).
    #[inline(always)]
    fn force<const DELAY: bool, const KD: bool>(&self, st: &mut MapState) -> f64 {
        let now = if KD { -self.kp * st.x - self.kd * st.v } else { -self.kp * st.x };
        if DELAY {
            std::mem::replace(&mut st.pending, now)
        } else {
            now
        }
    }

    /// Intervals that start sliding in one direction (`FWD`: `v > 0`), for as long as they
    /// do (at most up to `n`); `false` where `visit` asked to stop. The arithmetic of
    /// [`Consts::interval`] (bit-identical: `u − (−F)` is `u − F sgn v` for `v < 0`), but
    /// the friction force is a constant of the loop, not `F.copysign(v)`, whose two bit
    /// operations sat on the loop-carried chain from `v` to the next net force (C branches
    /// on the sign; LLVM made a branch on it a select): undamped map 1.14× → 0.99× C's time.
    #[inline(always)]
    fn slide<const FWD: bool, const DAMPED: bool, const DELAY: bool, const KD: bool, const ASYM: bool>(
        &self,
        st: &mut MapState,
        k: &mut usize,
        n: usize,
        visit: &mut impl FnMut(usize, MapState, Interval) -> bool,
    ) -> bool {
        let dry = self.dry::<ASYM>(if FWD { 1.0 } else { -1.0 });
        let (mut s, mut j) = (*st, *k);
        let mut go_on = true;
        // an interval that may hold a velocity zero ends the loop, so that the cold call is
        // outside it and the drive's constants stay in registers (0.99× instead of 1.02× C)
        let mut zero = None;
        while j < n && (if FWD { s.v > 0.0 } else { s.v < 0.0 }) {
            let u = self.force::<DELAY, KD>(&mut s);
            let a = u - dry;
            if self.zero_may_lie_within_ts(s.v, a) {
                zero = Some((u, a));
                break;
            }
            (s.x, s.v) = self.advance::<DAMPED>(s.x, s.v, a, &self.full);
            j += 1;
            if !visit(j - 1, s, Interval { u, ..Interval::default() }) {
                go_on = false;
                break;
            }
        }
        if let Some((u, a)) = zero {
            let mut info = Interval { u, ..Interval::default() };
            (s.x, s.v) = self.through_a_zero::<DAMPED, ASYM>(s.x, s.v, a, u, &mut info);
            j += 1;
            go_on = visit(j - 1, s, info);
        }
        (*st, *k) = (s, j);
        go_on
    }
}
