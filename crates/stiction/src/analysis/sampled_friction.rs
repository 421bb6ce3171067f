//! What dry friction does to sampled P/PD control (dissertation, seeds/001): from
//! `x(0) = x0`, `ẋ(0) = 0` the loop either settles in the dead zone `|x| ≤ F/kp`, diverges,
//! or keeps oscillating; below a critical initial amplitude it settles even where the
//! frictionless loop is unstable, with a concave vibration envelope.

use super::sampled_map::{MapState, SampledDrive};

/// Outcome of one run of the exact map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Rests for good after `samples` samples at position `x` (inside the dead zone).
    Settled {
        /// Samples simulated.
        samples: usize,
        /// Rest position [m].
        x: f64,
    },
    /// `|x|` exceeded the divergence bound after `samples` samples.
    Diverged {
        /// Samples simulated.
        samples: usize,
    },
    /// Neither within the horizon; `amplitude` is the largest `|x|` of the last tenth.
    Bounded {
        /// Largest |x| of the last tenth of the run [m].
        amplitude: f64,
    },
}

impl Outcome {
    /// Class code for charts: 0 settled, 1 bounded, 2 diverged.
    pub fn code(&self) -> u8 {
        match self {
            Outcome::Settled { .. } => 0,
            Outcome::Bounded { .. } => 1,
            Outcome::Diverged { .. } => 2,
        }
    }
    /// Class name.
    pub fn name(&self) -> &'static str {
        ["settled", "bounded", "diverged"][self.code() as usize]
    }
}

/// Run from `(x0, 0)` for at most `max_samples`; divergence when `|x| > blowup·|x0|`.
pub fn classify(d: &SampledDrive, x0: f64, max_samples: usize, blowup: f64) -> Outcome {
    let mut s = MapState { x: x0, v: 0.0, pending: 0.0 };
    let bound = blowup * x0.abs().max(f64::MIN_POSITIVE);
    let tail = max_samples - max_samples / 10;
    let mut amp: f64 = 0.0;
    for k in 0..max_samples {
        if d.settled(&s) {
            return Outcome::Settled { samples: k, x: s.x };
        }
        d.step(&mut s);
        if !s.x.is_finite() || s.x.abs() > bound {
            return Outcome::Diverged { samples: k + 1 };
        }
        if k >= tail {
            amp = amp.max(s.x.abs());
        }
    }
    if d.settled(&s) {
        return Outcome::Settled { samples: max_samples, x: s.x };
    }
    Outcome::Bounded { amplitude: amp }
}

/// The critical initial amplitude: the supremum of `x0` in `[lo, hi]` from which the loop
/// settles, by bisection (`iters` halvings) between a settling `lo` and a non-settling `hi`.
/// `None` if the bracket is not of that kind.
pub fn critical_amplitude(
    d: &SampledDrive,
    lo: f64,
    hi: f64,
    max_samples: usize,
    blowup: f64,
    iters: u32,
) -> Option<f64> {
    let settles = |x0: f64| matches!(classify(d, x0, max_samples, blowup), Outcome::Settled { .. });
    if !settles(lo) || settles(hi) {
        return None;
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..iters {
        let m = 0.5 * (a + b);
        if settles(m) {
            a = m
        } else {
            b = m
        }
    }
    Some(0.5 * (a + b))
}

/// The vibration envelope: peak `|x|` at the sampled velocity reversals, and whether the
/// peak sequence is concave (its second differences are all ≤ 0 within round-off).
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Successive peak amplitudes [m].
    pub peaks: Vec<f64>,
    /// All second differences of `peaks` ≤ 0.
    pub concave: bool,
}

/// Envelope of the run from `(x0, 0)` over at most `max_samples` samples.
pub fn envelope(d: &SampledDrive, x0: f64, max_samples: usize) -> Envelope {
    let states = d.simulate(x0, 0.0, max_samples);
    let mut peaks = vec![x0.abs()];
    for w in states.windows(3) {
        let (a, b, c) = (w[0].x.abs(), w[1].x.abs(), w[2].x.abs());
        if b >= a && b > c {
            peaks.push(b); // local maximum of |x| over the samples
        }
    }
    let tol = 1e-12 * x0.abs();
    let concave = peaks.len() >= 3 && peaks.windows(3).all(|p| p[2] - 2.0 * p[1] + p[0] <= tol);
    Envelope { peaks, concave }
}
