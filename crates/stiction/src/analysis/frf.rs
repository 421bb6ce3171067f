//! Frequency response of a drive with friction, numerically: for each frequency the system is
//! driven by `u = A sin(ω t)` until the transient has died (`settle` periods), and the first
//! harmonic of the output is projected out over `measure` further periods:
//! `a = (2/T) ∫ y sin ωt dt`, `b = (2/T) ∫ y cos ωt dt`, gain `sqrt(a² + b²)/A`, phase
//! `atan2(b, a)`. The ratio of the higher-harmonic energy to the first harmonic's is reported
//! as distortion (0 for a linear system). This is the lecture's FRF of cases (i)-(iii)
//! (seeds/000, Part I); for Coulomb friction the describing function `4 Fc/(π A)` is the
//! classical closed form it is tested against.

use crate::core::OdeSystem;
use crate::sim::{NullRecorder, Options, Sampling, Simulator, Status};
use rayon::prelude::*;

/// One frequency of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FrfPoint {
    /// Angular frequency ω [rad/s].
    pub omega: f64,
    /// First-harmonic gain |Y1|/A.
    pub gain: f64,
    /// First-harmonic phase [rad] (output relative to input).
    #[serde(rename = "phase_rad")]
    pub phase: f64,
    /// Higher-harmonic RMS over first-harmonic RMS (0 for a linear response).
    pub distortion: f64,
    /// Simulation status at this frequency (failed points are values, not aborts).
    pub ok: bool,
    /// Periods simulated before measuring.
    pub settle_periods: usize,
}

/// First-harmonic Fourier coefficients `(a, b)` of equally spaced samples `y` over whole
/// periods, and the RMS of what remains.
pub fn first_harmonic(t: &[f64], y: &[f64], omega: f64) -> (f64, f64, f64) {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let (mut a, mut b) = (0.0, 0.0);
    for (ti, yi) in t.iter().zip(y) {
        a += (yi - mean) * (omega * ti).sin();
        b += (yi - mean) * (omega * ti).cos();
    }
    a *= 2.0 / n;
    b *= 2.0 / n;
    let rest = t
        .iter()
        .zip(y)
        .map(|(ti, yi)| {
            let r = yi - mean - a * (omega * ti).sin() - b * (omega * ti).cos();
            r * r
        })
        .sum::<f64>()
        / n;
    (a, b, rest.sqrt())
}

/// Settings of a frequency response.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfSettings {
    /// Input amplitude `A`.
    pub amplitude: f64,
    /// Periods simulated before measuring, at most (`settle_tol` ends it earlier).
    pub settle: usize,
    /// Time simulated before measuring, at least [s]; in whole periods, and the bound of the
    /// settling is the larger of the two.
    pub settle_time: f64,
    /// The transient has died when the state at two successive period starts differs by at
    /// most `settle_tol` times its range over the period plus `atol`, in every component,
    /// twice in a row (0: always settle the whole bound).
    pub settle_tol: f64,
    /// Periods measured.
    pub measure: usize,
    /// Samples per period in the measurement.
    pub samples_per_period: usize,
}

/// Frequency response at each `omega`: `make(ω)` builds the system driven by
/// `A sin(ω t)` with its initial state (`None`: the point fails); `output` is the index of
/// the measured column among the states followed by the outputs. Frequencies run in parallel.
pub fn frequency_response<S, F>(
    omegas: &[f64],
    s: &FrfSettings,
    opts: &Options,
    output: usize,
    make: F,
) -> Vec<FrfPoint>
where
    S: OdeSystem,
    F: Fn(f64) -> Option<(S, Vec<f64>)> + Sync,
{
    omegas
        .par_iter()
        .map(|&w| {
            let period = 2.0 * std::f64::consts::PI / w;
            let mut failed = FrfPoint {
                omega: w,
                gain: f64::NAN,
                phase: f64::NAN,
                distortion: f64::NAN,
                ok: false,
                settle_periods: 0,
            };
            let Some((mut sys, x0)) = make(w) else { return failed };
            let Some((settle, x_settled)) = settle(&mut sys, x0, period, s, opts) else { return failed };
            failed.settle_periods = settle;
            let t_settle = settle as f64 * period;
            let t_end = (settle + s.measure) as f64 * period;
            let dt = period / s.samples_per_period as f64;
            // the measured periods with at most one step per sample (the samples then come
            // from short steps' dense output): recording and bounding the steps of the whole
            // run cost 10-100x
            let o = Options { sampling: Sampling::Interval(dt), h_max: opts.h_max.min(dt), ..opts.clone() };
            let sol = Simulator::new(o).run(&mut sys, t_settle, &x_settled, t_end);
            let ok = sol.status == Status::Success;
            let (start, end) = (0, s.measure * s.samples_per_period); // whole periods, end excluded
            let ns = sol.x.len();
            let col = if output < ns { &sol.x[output] } else { &sol.y[output - ns] };
            if !ok || col.len() < end {
                return failed;
            }
            let (a, b, rest) = first_harmonic(&sol.t[start..end], &col[start..end], w);
            let h1 = a.hypot(b);
            FrfPoint {
                omega: w,
                gain: h1 / s.amplitude,
                phase: b.atan2(a),
                distortion: if h1 > 0.0 { rest / (h1 / std::f64::consts::SQRT_2) } else { f64::NAN },
                ok,
                settle_periods: settle,
            }
        })
        .collect()
}

/// The range of every state over the accepted steps of a run.
#[derive(Default)]
struct Range {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl crate::sim::Recorder for Range {
    fn sample(&mut self, _t: f64, x: &[f64], _y: &[f64]) -> crate::sim::Flow {
        if self.lo.is_empty() {
            (self.lo, self.hi) = (x.to_vec(), x.to_vec());
        }
        for ((l, h), v) in self.lo.iter_mut().zip(&mut self.hi).zip(x) {
            *l = l.min(*v);
            *h = h.max(*v);
        }
        crate::sim::Flow::Continue
    }
}

/// Run the transient at the solver's own steps, unrecorded: first the whole periods that
/// `settle_time` asks for (at least one), then period by period until the state at the period
/// starts repeats (per state, `settle_tol` times its range over the period plus the solver's
/// `atol`: a position at rest at the period starts still has its swing as scale) or the
/// bound `max(settle, ⌈settle_time/T⌉)` is reached. Returns the periods run and the state then; `None` if a run fails. At low frequencies
/// this ends after a few periods where the bound would simulate ten or twenty (the shipped
/// FRF ran 8.8 s for this).
fn settle<S: OdeSystem>(
    sys: &mut S,
    x0: Vec<f64>,
    period: f64,
    s: &FrfSettings,
    opts: &Options,
) -> Option<(usize, Vec<f64>)> {
    let o = Options { sampling: Sampling::None, ..opts.clone() };
    let sim = Simulator::new(o);
    let floor = (s.settle_time / period).ceil() as usize;
    let bound = s.settle.max(floor);
    let first = if s.settle_tol > 0.0 { floor.max(1).min(bound) } else { bound };
    let rep = sim.run_with(sys, 0.0, &x0, first as f64 * period, &mut NullRecorder);
    if rep.status != Status::Success {
        return None;
    }
    let (mut done, mut x, mut calm) = (first, rep.x, 0);
    let steps = Simulator::new(Options { sampling: Sampling::EverySteps, ..opts.clone() });
    while done < bound && calm < 2 {
        let mut range = Range::default();
        let rep = steps.run_with(sys, done as f64 * period, &x, (done + 1) as f64 * period, &mut range);
        if rep.status != Status::Success {
            return None;
        }
        let same = x
            .iter()
            .zip(&rep.x)
            .zip(range.lo.iter().zip(&range.hi))
            .all(|((a, b), (lo, hi))| (a - b).abs() <= s.settle_tol * (hi - lo) + opts.tol.atol);
        calm = if same { calm + 1 } else { 0 };
        (x, done) = (rep.x, done + 1);
    }
    Some((done, x))
}
