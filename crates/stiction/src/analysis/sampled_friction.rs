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
    classify_traced::<false>(d, x0, 0.0, max_samples, blowup).0
}

/// [`classify`] from a moving start `(x0, v0)` (the dissertation's critical initial conditions
/// with both nonzero); divergence when `|x|` exceeds `blowup` times the frictionless swing
/// `sqrt(x0² + m v0²/kp)` of the start (`|x0|` when `v0 = 0`).
pub fn classify_from(d: &SampledDrive, x0: f64, v0: f64, max_samples: usize, blowup: f64) -> Outcome {
    classify_traced::<false>(d, x0, v0, max_samples, blowup).0
}

/// [`classify`] and, in the same pass, the concavity of the envelope when the run settles
/// ([`envelope`]'s `concave`, `None` when it does not settle or has fewer than three peaks):
/// the chart's two answers from one simulation, without storing the states.
pub fn classify_with_envelope(
    d: &SampledDrive,
    x0: f64,
    max_samples: usize,
    blowup: f64,
) -> (Outcome, Option<bool>) {
    let (o, peaks) = classify_traced::<true>(d, x0, 0.0, max_samples, blowup);
    let concave = match o {
        Outcome::Settled { samples, .. } if samples > 0 && peaks.count >= 3 => Some(peaks.concave),
        _ => None,
    };
    (o, concave)
}

/// What [`classify`] watches after every sample.
struct Watch<const PEAKS: bool> {
    bound: f64,
    tail: usize,
    amp: f64,
    end: Option<Outcome>,
    peaks: Peaks,
}

impl<const PEAKS: bool> Watch<PEAKS> {
    /// After sample `k` (from 0) reached `st`: go on?
    #[inline(always)]
    fn see(&mut self, d: &SampledDrive, k: usize, st: MapState) -> bool {
        if PEAKS {
            self.peaks.push(st.x);
        }
        if !st.x.is_finite() || st.x.abs() > self.bound {
            self.end = Some(Outcome::Diverged { samples: k + 1 });
            return false;
        }
        if k >= self.tail {
            self.amp = self.amp.max(st.x.abs());
        }
        if d.settled(&st) {
            self.end = Some(Outcome::Settled { samples: k + 1, x: st.x });
            return false;
        }
        true
    }
}

/// [`classify`], tracking the peaks of `|x|` where `PEAKS`.
fn classify_traced<const PEAKS: bool>(
    d: &SampledDrive,
    x0: f64,
    v0: f64,
    max_samples: usize,
    blowup: f64,
) -> (Outcome, Peaks) {
    let mut s = MapState { x: x0, v: v0, pending: 0.0 };
    // `|x0|` exactly when at rest (the charts' bound, bit for bit)
    let swing =
        if v0 == 0.0 { x0.abs() } else { (x0 * x0 + d.m * v0 * v0 / d.kp.max(f64::MIN_POSITIVE)).sqrt() };
    let mut w = Watch::<PEAKS> {
        bound: blowup * swing.max(f64::MIN_POSITIVE),
        tail: max_samples - max_samples / 10,
        amp: 0.0,
        end: None,
        peaks: Peaks::new(x0),
    };
    if d.settled(&s) {
        w.end = Some(Outcome::Settled { samples: 0, x: s.x });
    } else {
        d.iterate(&mut s, max_samples, |k, st, _| w.see(d, k, st));
    }
    (w.end.unwrap_or(Outcome::Bounded { amplitude: w.amp }), w.peaks)
}

/// Peaks of `|x|` over a sequence of sample positions (local maxima `b ≥ a`, `b > c`,
/// starting with `|x0|`) and whether their second differences all stay ≤ `1e-12 |x0|`:
/// kept as a running state, so the envelope needs no stored run.
struct Peaks {
    tol: f64,
    /// The last two values of `|x|` (before the second value, NaN and `|x0|`: every
    /// comparison with NaN is false, so no peak is found at `x0`).
    prev: [f64; 2],
    /// The last two peaks.
    last: [f64; 2],
    count: usize,
    concave: bool,
    /// Every peak, when the caller wants them.
    all: Option<Vec<f64>>,
}

impl Peaks {
    fn new(x0: f64) -> Peaks {
        let a = x0.abs();
        Peaks { tol: 1e-12 * a, prev: [f64::NAN, a], last: [0.0, a], count: 1, concave: true, all: None }
    }

    #[inline(always)]
    fn push(&mut self, x: f64) {
        let c = x.abs();
        let [a, b] = self.prev;
        if b >= a && b > c {
            if self.count >= 2 && b - 2.0 * self.last[1] + self.last[0] > self.tol {
                self.concave = false;
            }
            self.last = [self.last[1], b];
            self.count += 1;
            if let Some(all) = &mut self.all {
                all.push(b);
            }
        }
        self.prev = [b, c];
    }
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
    let mut p = Peaks { all: Some(vec![x0.abs()]), ..Peaks::new(x0) };
    let mut s = MapState { x: x0, v: 0.0, pending: 0.0 };
    d.iterate(&mut s, max_samples, |_, st, _| {
        p.push(st.x);
        true
    });
    let concave = p.count >= 3 && p.concave;
    Envelope { peaks: p.all.unwrap_or_default(), concave }
}
