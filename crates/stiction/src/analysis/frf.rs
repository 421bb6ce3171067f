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
    /// Periods simulated before measuring (at least).
    pub settle: usize,
    /// Time simulated before measuring (at least) [s]; the larger of the two, in whole periods.
    pub settle_time: f64,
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
            let failed =
                FrfPoint { omega: w, gain: f64::NAN, phase: f64::NAN, distortion: f64::NAN, ok: false };
            let Some((mut sys, x0)) = make(w) else { return failed };
            let settle = s.settle.max((s.settle_time / period).ceil() as usize);
            let t_settle = settle as f64 * period;
            let t_end = (settle + s.measure) as f64 * period;
            let dt = period / s.samples_per_period as f64;
            // the transient at the solver's own steps, unrecorded; then the measured periods
            // with at most one step per sample (the samples then come from short steps'
            // dense output): recording and bounding the steps of the whole run cost 10-100x
            let o = Options { sampling: Sampling::None, ..opts.clone() };
            let rep = Simulator::new(o).run_with(&mut sys, 0.0, &x0, t_settle, &mut NullRecorder);
            if rep.status != Status::Success {
                return failed;
            }
            let o = Options { sampling: Sampling::Interval(dt), h_max: opts.h_max.min(dt), ..opts.clone() };
            let sol = Simulator::new(o).run(&mut sys, t_settle, &rep.x, t_end);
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
            }
        })
        .collect()
}
