//! A fit's results as values (`Serialize`: the JSON of `stiction fit`). The set-ups of the
//! modes are in [`super::setup`], the optimisation and verdict in [`super::driver`].

use super::free::Free;
use super::lm;
use super::stats::{Goodness, Statistics, Verdict};
use super::Fit;
use crate::experiment::Experiment;
use serde::Serialize;
use std::ops::Range;

/// Version of the fit JSON layout. 2 (2026-12-25): the verdict's statuses `lack_of_fit`,
/// `not_converged`, `failed` and its `diagnostics`; `se_hac`/`ci95_hac` per parameter and
/// `se_hac`, `ci95_hac`, `hac_lags` in the statistics; `notes` per model;
/// `optimiser.failures` by reason.
pub const FIT_SCHEMA_VERSION: u32 = 2;

/// Every model's fit.
#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    /// Layout version.
    pub schema_version: u32,
    /// The fit's name.
    pub name: String,
    /// What it is about.
    pub description: String,
    /// The mode.
    pub mode: &'static str,
    /// The data as read.
    pub data: DataInfo,
    /// One entry per `[[model]]`.
    pub models: Vec<ModelFit>,
}

/// What was read from the data file.
#[derive(Debug, Clone, Serialize)]
pub struct DataInfo {
    /// The file.
    pub file: String,
    /// Rows in the file.
    pub rows_read: usize,
    /// Rows kept after decimation (the others are counted, not silently lost).
    pub rows_kept: usize,
    /// Where the velocity came from.
    pub velocity_from: String,
    /// The fitted data role.
    pub signal: String,
    /// Units of the series columns: `t`, `x`, `v` and the fitted signal (the data are in SI
    /// after the `[data]` scale factors; a simulation-mode fit of a rotary plant is in rad).
    pub units: std::collections::BTreeMap<String, String>,
    /// Fitting window [s].
    pub fit_window: [f64; 2],
    /// Validation window [s].
    pub validation_window: Option<[f64; 2]>,
}

/// One fitted parameter.
#[derive(Debug, Clone, Serialize)]
pub struct ParamFit {
    /// Path, e.g. `friction.sigma0`.
    pub path: String,
    /// Unit.
    pub unit: &'static str,
    /// Start value.
    pub start: f64,
    /// Fitted value.
    pub value: f64,
    /// Standard error.
    pub se: f64,
    /// 95 % confidence interval.
    pub ci95: [f64; 2],
    /// Newey–West standard error (survives correlated residuals; `identify::hac`).
    pub se_hac: f64,
    /// Its 95 % interval.
    pub ci95_hac: [f64; 2],
    /// Ended on a bound.
    pub at_bound: bool,
}

impl ParamFit {
    /// The fitted parameters of `free` from an optimum and its statistics.
    pub(super) fn list(free: &Free, o: &lm::Outcome, st: &Statistics) -> Vec<ParamFit> {
        (0..free.paths.len())
            .map(|i| ParamFit {
                path: free.paths[i].clone(),
                unit: free.units[i],
                start: free.start[i],
                value: o.p[i],
                se: st.se[i],
                ci95: st.ci95[i],
                se_hac: st.se_hac[i],
                ci95_hac: st.ci95_hac[i],
                at_bound: o.at_bound[i],
            })
            .collect()
    }
}

/// The optimiser's account.
#[derive(Debug, Clone, Serialize)]
pub struct Optimiser {
    /// Iterations of the best start.
    pub iterations: usize,
    /// Residual evaluations over all starts.
    pub evaluations: usize,
    /// Trial points that could not be evaluated (penalised and rejected).
    pub failed_evaluations: usize,
    /// The same by reason (numbers written `#`), e.g. "… violates `fs >= fc` …": 9.
    pub failures: std::collections::BTreeMap<String, usize>,
    /// Jumps along the path the best start tried (`[fit] jumps`).
    pub jumps_tried: usize,
    /// Of those, the jumps it took.
    pub jumps_taken: usize,
    /// Why the best start stopped.
    pub stop: &'static str,
    /// Starts tried; index of the best (0: the given start).
    pub starts: usize,
    /// Index of the best start.
    pub best_start: usize,
    /// Final cost `½ Σ r²`.
    pub cost: f64,
    /// Wall time [s].
    pub wall_s: f64,
}

/// One model's fit.
#[derive(Debug, Clone, Serialize)]
pub struct ModelFit {
    /// The `[[model]]` label.
    pub label: String,
    /// The friction model (or the experiment) fitted.
    pub model: String,
    /// The verdict's status: `"identifiable"`, `"ill_conditioned"`, `"lack_of_fit"`,
    /// `"not_converged"`.
    pub status: &'static str,
    /// The fitted parameters.
    pub parameters: Vec<ParamFit>,
    /// Standard errors, intervals, correlations, condition number.
    pub statistics: Statistics,
    /// What the data cannot determine, in words.
    pub verdict: Verdict,
    /// Goodness on the fitting window.
    pub fit: Goodness,
    /// Goodness on the held-out validation window.
    pub validation: Option<Goodness>,
    /// The optimiser's account.
    pub optimiser: Optimiser,
    /// The fitted model as a TOML `[friction]` table (static, prescribed) or the fitted
    /// experiment document (simulation).
    pub fitted: toml::Table,
    /// Earlier stages of a recipe (empty for a single fit).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub stages: Vec<Stage>,
    /// What the fit changed on its own and why (a start moved onto an inequality's boundary).
    pub notes: Vec<String>,
    /// Measured and modelled signal over the fit and validation windows (for plots, CSV).
    #[serde(skip)]
    pub series: Series,
}

/// One stage of a recipe: what it fitted and how well.
#[derive(Debug, Clone, Serialize)]
pub struct Stage {
    /// What the stage does.
    pub name: String,
    /// Its parameters.
    pub parameters: Vec<ParamFit>,
    /// Its goodness on the fitting window.
    pub fit: Goodness,
}

impl Stage {
    /// The stage summary of a fit.
    pub fn of(name: &str, m: &ModelFit) -> Self {
        Stage { name: name.into(), parameters: m.parameters.clone(), fit: m.fit.clone() }
    }
}

/// Measurement and model side by side.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Time [s] (static mode: sample or segment time).
    pub t: Vec<f64>,
    /// Position [m] where known.
    pub x: Vec<f64>,
    /// Velocity [m/s] where known.
    pub v: Vec<f64>,
    /// The measured signal.
    pub measured: Vec<f64>,
    /// The fitted model's signal.
    pub model: Vec<f64>,
    /// Samples of the fitting window.
    pub fit: Range<usize>,
    /// Samples of the validation window.
    pub validation: Option<Range<usize>>,
}

impl FitReport {
    pub(super) fn new(fit: &Fit, models: Vec<ModelFit>) -> Self {
        let d = &fit.data;
        FitReport {
            schema_version: FIT_SCHEMA_VERSION,
            name: fit.file.fit.name.clone(),
            description: fit.file.fit.description.clone(),
            mode: fit.file.fit.mode.name(),
            data: DataInfo {
                file: d.source.display().to_string(),
                rows_read: d.rows_read,
                rows_kept: d.rows_kept,
                velocity_from: d.velocity_from.clone(),
                signal: fit.signal().to_string(),
                units: series_units(fit),
                fit_window: fit.file.data.fit,
                validation_window: fit.file.data.validate,
            },
            models,
        }
    }
}

/// The units of `t`, `x`, `v` and the fitted signal: a simulation-mode fit's by its
/// experiment's plant, the contact's (m, m/s, N) otherwise.
fn series_units(fit: &Fit) -> std::collections::BTreeMap<String, String> {
    use crate::core::units::{unit_of, UnitSystem};
    let units = match (fit.file.fit.mode, &fit.file.fit.experiment) {
        (super::spec::Mode::Simulation, Some(file)) => {
            Experiment::from_file(fit.base.join(file)).and_then(|e| e.units()).unwrap_or_default()
        }
        _ => UnitSystem::Linear,
    };
    let signal = fit.signal();
    // the data roles: `f` is the friction force, `u` the command, `normal` a force
    let role = |r: &str| match r {
        "f" | "normal" => unit_of("friction", units),
        r => unit_of(r, units),
    };
    ["t", "x", "v", signal].iter().map(|r| (r.to_string(), role(r).to_string())).collect()
}
