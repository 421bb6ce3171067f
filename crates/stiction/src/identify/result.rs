//! One model's fit from set-up to verdict, and the results as values (`Serialize`: the
//! JSON of `stiction fit`).

use super::data::Dataset;
use super::free::{friction_rows, latin_hypercube, resolve, Free};
use super::lm::{self, Problem};
use super::prescribed::{PrescribedProblem, REPORT_STEPS_PER_SAMPLE, STEPS_PER_SAMPLE};
use super::simulated::{with_values, SimulatedProblem};
use super::spec::{Mode, ModelSpec};
use super::static_fit::{segments, StaticProblem};
use super::stats::{self, Goodness, Statistics, Verdict};
use super::Fit;
use crate::experiment::Experiment;
use crate::model::input::Input;
use crate::scenario::SpecError;
use serde::Serialize;
use std::ops::Range;
use std::sync::Arc;

/// Version of the fit JSON layout.
pub const FIT_SCHEMA_VERSION: u32 = 1;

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
    /// `"identifiable"`, `"ill_conditioned"` (the verdict) .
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

/// A mode's problems: the fit window's, and one over fit ∪ validation for the report.
pub(super) struct Setup {
    pub free: Free,
    pub model: String,
    pub fit: Box<dyn Problem>,
    pub eval: Box<dyn Problem>,
    pub series: Series,
    pub fd_step: f64,
    /// The fitted model as a table, from the fitted free values.
    pub fitted: Box<dyn Fn(&[f64]) -> Result<toml::Table, String>>,
    /// Stages run before (the inverse-dynamics start).
    pub stages: Vec<Stage>,
}

/// Fit one `[[model]]`.
pub(super) fn fit_model(
    fit: &Fit,
    m: &ModelSpec,
    at: &str,
    progress: &mut dyn FnMut(&lm::Progress),
) -> Result<ModelFit, SpecError> {
    let started = std::time::Instant::now();
    let s = match fit.file.fit.mode {
        Mode::Static => static_setup(fit, m, at)?,
        Mode::Prescribed => prescribed_setup(fit, m, at)?,
        Mode::Simulation => simulation_setup(fit, m, at, progress)?,
        Mode::LugreRecipe => return super::recipe::run(fit, m, at, progress),
    };
    finish(fit, m, s, started, progress)
}

/// Optimise a set-up from its start (and the Latin-hypercube starts) and report.
pub(super) fn finish(
    fit: &Fit,
    m: &ModelSpec,
    s: Setup,
    started: std::time::Instant,
    progress: &mut dyn FnMut(&lm::Progress),
) -> Result<ModelFit, SpecError> {
    let f = &fit.file.fit;
    let central = f.jacobian == super::spec::Jacobian::Central;
    let frozen = f.jacobian == super::spec::Jacobian::Frozen && s.fit.replays();
    // the set-ups give the forward step sqrt(tol); the central one is tol^(1/3) = step^(2/3);
    // a frozen grid has no integration noise in its quotients, only truncation and round-off
    let fd_step = match (central, frozen) {
        (true, _) => s.fd_step.powf(2.0 / 3.0),
        (false, true) => lm::FROZEN_FD_STEP,
        (false, false) => s.fd_step,
    };
    let opts = lm::Options {
        max_iter: f.max_iter,
        fd_step,
        central,
        frozen,
        max_step: f.max_step,
        jumps: f.jumps,
        ..lm::Options::default()
    };
    let mut starts = vec![s.free.start.clone()];
    let extra = m.multistart.unwrap_or(f.multistart).min(1000);
    if extra > 0 {
        starts.extend(latin_hypercube(&s.free, extra, f.seed));
    }
    let (mut best, mut best_k, mut evaluations, mut failed) = (None::<lm::Outcome>, 0, 0, 0);
    let mut first_error = None;
    for (k, p0) in starts.iter().enumerate() {
        match lm::minimise(s.fit.as_ref(), &s.free.coords, p0, &opts, progress) {
            Ok(o) => {
                evaluations += o.evaluations;
                failed += o.failed_evaluations;
                if best.as_ref().is_none_or(|b| o.cost < b.cost) {
                    best = Some(o);
                    best_k = k;
                }
            }
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    let Some(o) = best else {
        return Err(SpecError::at(
            format!("model `{}`", m.label),
            format!("no start could be evaluated: {}", first_error.unwrap_or_default()),
        ));
    };
    let st = stats::statistics(&o.jacobian, &o.r, &o.p);
    let verdict = stats::verdict(&s.free.paths, &o.p, &st, &o.at_bound, &o.unevaluated);
    let mut series = s.series;
    let label_err = |e: String| SpecError::at(format!("model `{}`", m.label), e);
    series.model = s.eval.predict(&o.p).map_err(label_err)?;
    series.measured = s.eval.measured().to_vec();
    let r: Vec<f64> = series.model.iter().zip(&series.measured).map(|(a, b)| a - b).collect();
    let fit_g = Goodness::of(&r[series.fit.clone()], &series.measured[series.fit.clone()]);
    let validation = series.validation.clone().map(|w| Goodness::of(&r[w.clone()], &series.measured[w]));
    let parameters = ParamFit::list(&s.free, &o, &st);
    Ok(ModelFit {
        label: m.label.clone(),
        model: s.model,
        status: verdict.status,
        parameters,
        statistics: st,
        verdict,
        fit: fit_g,
        validation,
        optimiser: Optimiser {
            iterations: o.iterations,
            evaluations,
            failed_evaluations: failed,
            jumps_tried: o.jumps_tried,
            jumps_taken: o.jumps_taken,
            stop: o.stop,
            starts: starts.len(),
            best_start: best_k,
            cost: o.cost,
            wall_s: started.elapsed().as_secs_f64(),
        },
        fitted: (s.fitted)(&o.p).map_err(label_err)?,
        stages: s.stages,
        series,
    })
}

/// The `[friction]` table of a model, required in the friction modes.
fn friction_table<'a>(m: &'a ModelSpec, at: &str) -> Result<&'a toml::Table, SpecError> {
    m.friction.as_ref().ok_or_else(|| {
        SpecError::at(
            format!("{at}.friction"),
            "give the model to fit: friction = { model = \"lugre\", ... }",
        )
    })
}

/// A friction model's fitted values as a `[friction]` table (every parameter, by name).
pub(super) fn friction_fitted(
    base: &dyn crate::FrictionModel,
    values: &[f64],
    index: &[usize],
) -> impl Fn(&[f64]) -> Result<toml::Table, String> {
    let (base, values, index) = (base.clone_box(), values.to_vec(), index.to_vec());
    move |p: &[f64]| {
        let m = super::free::with_free(base.as_ref(), &values, &index, p)?;
        let mut t = toml::Table::new();
        t.insert("model".into(), m.name().into());
        // the element count, always: scalars k1, w2, … alone would leave a default count
        // (a model without elements refuses the key)
        if crate::model::friction::registry::find(m.name()).is_some_and(|e| e.has_elements) {
            t.insert("elements".into(), (m.n_switches() as i64).into());
        }
        for (s, v) in m.params().iter().zip(m.values()) {
            t.insert(s.name.clone(), v.into());
        }
        Ok(t)
    }
}

/// The samples reported for a time-series mode: from the fit window's start to the end of
/// the later window.
fn report_span(d: &Dataset) -> Range<usize> {
    d.fit.start..d.validate.as_ref().map_or(d.fit.end, |w| w.end.max(d.fit.end))
}

/// Measured time, position and velocity over [`report_span`], with the windows inside it.
fn time_series(d: &Dataset) -> Series {
    let span = report_span(d);
    let off = d.fit.start;
    let cut = |role: &str| d.get(role).map(|c| c[span.clone()].to_vec()).unwrap_or_default();
    Series {
        t: d.t[span.clone()].to_vec(),
        x: cut("x"),
        v: cut("v"),
        fit: 0..d.fit.len(),
        validation: d.validate.as_ref().map(|w| w.start - off..w.end - off),
        ..Series::default()
    }
}

fn static_setup(fit: &Fit, m: &ModelSpec, at: &str) -> Result<Setup, SpecError> {
    let table = friction_table(m, at)?;
    let (model, rows) = friction_rows(table, at)?;
    let d = &fit.data;
    let (v, f) = (d.need("v", "static mode")?, d.need(fit.signal(), "static mode")?);
    let pairs = |w: &Range<usize>| -> Vec<(f64, f64, f64)> {
        match &fit.file.fit.segments {
            Some(s) => segments(&d.t[w.clone()], &v[w.clone()], &f[w.clone()], s),
            None => w.clone().map(|i| (d.t[i], v[i], f[i])).collect(),
        }
    };
    let fit_pairs = pairs(&d.fit);
    if fit_pairs.len() < 2 {
        return Err(SpecError::at(
            "fit.segments",
            format!("{} steady segments in the fit window; need 2 or more", fit_pairs.len()),
        ));
    }
    let val_pairs = d.validate.as_ref().map(pairs).unwrap_or_default();
    // default free: the parameters the steady curve depends on at these velocities
    let values = model.values();
    let sensitive: Vec<String> = rows
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let mut p = values.clone();
            p[*i] = if p[*i] != 0.0 { p[*i] * 1.01 } else { 1e-3 };
            model.with_values(&p).is_ok_and(|mm| {
                fit_pairs.iter().any(|(_, v, _)| (mm.steady_force(*v) - model.steady_force(*v)).abs() > 0.0)
            })
        })
        .map(|(_, r)| r.0.clone())
        .collect();
    let free = resolve(m, at, &rows, &sensitive)?;
    let problem = |ps: &[(f64, f64, f64)]| StaticProblem {
        base: model.clone(),
        values: values.clone(),
        index: free.index.clone(),
        v: ps.iter().map(|p| p.1).collect(),
        f: ps.iter().map(|p| p.2).collect(),
    };
    let all: Vec<(f64, f64, f64)> = fit_pairs.iter().chain(&val_pairs).copied().collect();
    let n_fit = fit_pairs.len();
    let series = Series {
        t: all.iter().map(|p| p.0).collect(),
        v: all.iter().map(|p| p.1).collect(),
        fit: 0..n_fit,
        validation: (!val_pairs.is_empty()).then_some(n_fit..all.len()),
        ..Series::default()
    };
    Ok(Setup {
        fitted: Box::new(friction_fitted(model.as_ref(), &values, &free.index)),
        model: model.name().to_string(),
        fit: Box::new(problem(&fit_pairs)),
        eval: Box::new(problem(&all)),
        free,
        series,
        fd_step: 1e-7,
        stages: Vec::new(),
    })
}

fn prescribed_setup(fit: &Fit, m: &ModelSpec, at: &str) -> Result<Setup, SpecError> {
    let table = friction_table(m, at)?;
    let (model, rows) = friction_rows(table, at)?;
    let d = &fit.data;
    let v = d.need("v", "prescribed-motion mode (or `x`, differentiated)")?;
    let f = d.need(fit.signal(), "prescribed-motion mode")?;
    let all_free: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
    let free = resolve(m, at, &rows, &all_free)?;
    let first = d.t.partition_point(|&t| t < d.t[d.fit.start] - fit.file.data.warmup);
    let span = report_span(d);
    let velocity = Arc::new(Input::Pwl((first..span.end).map(|i| (d.t[i], v[i])).collect()));
    let x0 = d.get("x").map_or(0.0, |x| x[first]);
    let values = model.values();
    let problem = |w: Range<usize>, steps_per_sample: u64| PrescribedProblem {
        base: model.clone(),
        values: values.clone(),
        index: free.index.clone(),
        velocity: velocity.clone(),
        t0: d.t[first],
        x0,
        times: d.t[w.clone()].into(),
        f: f[w].to_vec(),
        rtol: fit.file.fit.rtol,
        steps_per_sample,
    };
    let series = time_series(d);
    Ok(Setup {
        fitted: Box::new(friction_fitted(model.as_ref(), &values, &free.index)),
        model: model.name().to_string(),
        fit: Box::new(problem(d.fit.clone(), STEPS_PER_SAMPLE)),
        eval: Box::new(problem(span, REPORT_STEPS_PER_SAMPLE)),
        free,
        series,
        fd_step: fit.file.fit.rtol.sqrt().clamp(1e-7, 1e-3),
        stages: Vec::new(),
    })
}

fn simulation_setup(
    fit: &Fit,
    m: &ModelSpec,
    at: &str,
    progress: &mut dyn FnMut(&lm::Progress),
) -> Result<Setup, SpecError> {
    let file = fit.file.fit.experiment.as_ref().ok_or_else(|| {
        SpecError::at("fit.experiment", "simulation mode needs the experiment file to simulate")
    })?;
    let mut e = Experiment::from_file(fit.base.join(file))
        .map_err(|e| SpecError { path: format!("fit.experiment: {}", e.path), ..e })?;
    if let Some(t) = &m.friction {
        e.set("friction", toml::Value::Table(t.clone()))?;
    }
    let rows: Vec<(String, crate::core::ParamSpec, f64)> =
        e.parameters()?.into_iter().map(|p| (p.path, p.spec, p.value)).collect();
    let mut free = resolve(m, at, &rows, &[])?;
    for (path, v) in free.paths.iter().zip(&free.start) {
        e.set(path, *v)?;
    }
    let d = &fit.data;
    let rtol = e.build_selected()?.scenario.options.tol.rtol;
    let mut stages = Vec::new();
    if let Some(inv) = fit.file.fit.inverse_dynamics {
        let f = &fit.file.fit;
        let opts = lm::Options {
            frozen: f.jacobian == super::spec::Jacobian::Frozen,
            jumps: f.jumps,
            ..lm::Options::default()
        };
        stages.push(super::inverse::start(d, &e, &mut free, inv, rtol, opts, progress)?);
        for (path, v) in free.paths.iter().zip(&free.start) {
            e.set(path, *v)?;
        }
    }
    let y = d.need(fit.signal(), "simulation mode")?;
    let column = fit.file.fit.output.clone().unwrap_or_else(|| "x".into());
    let problem = |w: Range<usize>, steps_per_sample: u64| SimulatedProblem {
        experiment: e.clone(),
        paths: free.paths.clone(),
        column: column.clone(),
        times: d.t[w.clone()].into(),
        y: y[w].to_vec(),
        steps_per_sample,
    };
    let span = report_span(d);
    let series = time_series(d);
    let (base, paths) = (e.clone(), free.paths.clone());
    Ok(Setup {
        fitted: Box::new(move |p: &[f64]| Ok(with_values(&base, &paths, p)?.document().clone())),
        model: file.clone(),
        fit: Box::new(problem(d.fit.clone(), STEPS_PER_SAMPLE)),
        eval: Box::new(problem(span, REPORT_STEPS_PER_SAMPLE)),
        free,
        series,
        fd_step: rtol.sqrt().clamp(1e-7, 1e-3),
        stages,
    })
}
