//! `[analysis.frf]`: the frequency response of the experiment. Per frequency `ω` (`n`
//! log-spaced from `from` to `to` [rad/s]) the run is rebuilt with `[input]` =
//! `amplitude·sin(ω t)`, simulated past its transient, and the first harmonic of `output` is
//! measured (`analysis::frf`: gain, phase, distortion). Frequencies run in parallel.

use super::{positive, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::analysis::describing::{coulomb_first_order_response, DescribingFunction};
use crate::analysis::frf::{frequency_response, FrfPoint, FrfSettings};
use crate::model::input::SineParams;
use crate::scenario::error::did_you_mean;
use crate::scenario::spec::{InputSpec, PlantSpec};
use crate::scenario::{build_spec, Scenario, SpecError};
use serde::{Deserialize, Serialize};

/// The frequency-response analysis.
pub struct Frf;

/// `[analysis.frf]`: frequencies `n` log-spaced from `from` to `to` [rad/s].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrfConfig {
    /// Lowest frequency [rad/s].
    pub from: f64,
    /// Highest frequency [rad/s].
    pub to: f64,
    /// Number of frequencies.
    pub n: usize,
    /// Input amplitude [N, or the input's unit].
    pub amplitude: f64,
    /// Measured column (a state or an output), e.g. `w`.
    pub output: String,
    /// Periods before measuring, at most: settling ends earlier once the state at two
    /// successive period starts agrees to `settle_tol`, twice in a row.
    #[serde(default = "settle")]
    pub settle: usize,
    /// Time before measuring, at least [s], for slow transients at high frequency; the
    /// bound of the settling is the larger of the two.
    #[serde(default)]
    pub settle_time: f64,
    /// Relative change of the state from one period start to the next below which the
    /// transient counts as gone (0: always settle the whole bound).
    #[serde(default = "settle_tol")]
    pub settle_tol: f64,
    /// Periods measured.
    #[serde(default = "measure")]
    pub measure: usize,
    /// Samples per period.
    #[serde(default = "samples")]
    pub samples: usize,
}

fn settle() -> usize {
    20
}
fn settle_tol() -> f64 {
    1e-6
}
fn measure() -> usize {
    4
}
fn samples() -> usize {
    400
}

/// The frequency response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrfResult {
    /// Measured column.
    pub output: String,
    /// Input amplitude.
    pub amplitude: f64,
    /// One point per frequency, ascending.
    pub points: Vec<FrfPoint>,
    /// The describing-function prediction at the same frequencies, where it applies: an
    /// open-loop first-order drive or free mass (`k = 0`) with Coulomb (+ viscous) friction,
    /// measured at its velocity or position (`analysis::describing`); `null` otherwise.
    pub describing_function: Option<DescribingFunction>,
}

/// `(J, D, Fc, velocity column, position column)` of a loop the describing function covers.
fn describable(sc: &Scenario) -> Option<(f64, f64, f64, &'static str, &'static str)> {
    if sc.spec.controller.is_some() || sc.spec.compensation.is_some() || sc.spec.sampling.is_some() {
        return None;
    }
    let (j, d, v, x) = match &sc.spec.plant {
        PlantSpec::FirstOrderDrive(p) => (p.j, p.d, "w", "theta"),
        PlantSpec::Mass(p) if p.k == 0.0 => (p.m, 0.0, "v", "x"),
        _ => return None,
    };
    if !matches!(sc.friction_name.as_str(), "coulomb" | "coulomb_viscous" | "viscous") {
        return None;
    }
    let param = |n: &str| sc.friction_params.iter().find(|p| p.0 == n).map_or(0.0, |p| p.1);
    Some((j, d + param("sigma2"), param("fc"), v, x))
}

impl FrfConfig {
    /// The frequencies [rad/s], log-spaced.
    pub fn omegas(&self) -> Vec<f64> {
        (0..self.n)
            .map(|k| {
                if self.n == 1 {
                    self.from
                } else {
                    self.from * (self.to / self.from).powf(k as f64 / (self.n - 1) as f64)
                }
            })
            .collect()
    }
}

impl Analysis for Frf {
    const NAME: &'static str = "frf";
    const DOC: &'static str = "frequency response: first-harmonic gain, phase and distortion per frequency";
    type Config = FrfConfig;
    type Output = FrfResult;

    fn prepare(f: &FrfConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        let ok = f.from.is_finite() && f.from > 0.0 && f.to.is_finite() && f.to >= f.from;
        if !ok {
            return Err(SpecError::at(
                "",
                format!("frequencies {}..{} must satisfy 0 < from <= to", f.from, f.to),
            ));
        }
        if f.n == 0 || f.n > 10_000 || f.measure == 0 || f.samples < 8 || f.samples > 100_000 {
            return Err(SpecError::at("", "need 1 <= n <= 10000, measure >= 1, 8 <= samples <= 100000"));
        }
        positive("amplitude", f.amplitude)?;
        if !(f.settle_time.is_finite() && f.settle_time >= 0.0) {
            return Err(SpecError::at(
                "settle_time",
                format!("value {} is out of range: allowed [0, inf)", f.settle_time),
            ));
        }
        if !(f.settle_tol.is_finite() && (0.0..1.0).contains(&f.settle_tol)) {
            return Err(SpecError::at(
                "settle_tol",
                format!("value {} is out of range: allowed [0, 1)", f.settle_tol),
            ));
        }
        let names = column_names(sc);
        if !names.contains(&f.output) {
            return Err(SpecError::at(
                "output",
                format!(
                    "unknown column `{}`; columns: {}{}",
                    f.output,
                    names.join(", "),
                    did_you_mean(&f.output, names.iter().map(String::as_str))
                ),
            ));
        }
        Ok(Vec::new())
    }

    fn evaluate(f: &FrfConfig, run: &BaseRun<'_>) -> Result<FrfResult, String> {
        let sc = run.scenario;
        let output = column_names(sc).iter().position(|n| *n == f.output).unwrap_or(0);
        let settings = FrfSettings {
            amplitude: f.amplitude,
            settle: f.settle,
            settle_time: f.settle_time,
            settle_tol: f.settle_tol,
            measure: f.measure,
            samples_per_period: f.samples,
        };
        let (base, label) = (&sc.spec, &sc.label);
        let points = frequency_response(&f.omegas(), &settings, &sc.options, output, |w| {
            let mut spec = base.clone();
            spec.input =
                InputSpec::Sine(SineParams { offset: 0.0, amplitude: f.amplitude, omega: w, phase: 0.0 });
            spec.analysis = Default::default();
            spec.variant.clear();
            build_spec(&spec, label.clone()).ok().map(|s| (s.system, s.x0))
        });
        let omegas: Vec<f64> = points.iter().map(|p| p.omega).collect();
        let describing_function = describable(sc).and_then(|(j, d, fc, v, x)| {
            let mut df = coulomb_first_order_response(j, d, fc, f.amplitude, &omegas);
            if f.output == x {
                // the position is the velocity integrated: gain / ω, phase − 90°
                for p in &mut df {
                    p.gain /= p.omega;
                    p.phase -= std::f64::consts::FRAC_PI_2;
                }
            }
            (f.output == v || f.output == x).then_some(DescribingFunction { j, d, fc, points: df })
        });
        Ok(FrfResult { output: f.output.clone(), amplitude: f.amplitude, points, describing_function })
    }
}

fn column_names(sc: &Scenario) -> Vec<String> {
    sc.system.state_names().into_iter().chain(sc.system.output_names()).collect()
}
