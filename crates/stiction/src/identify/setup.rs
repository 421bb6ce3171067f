//! The problems of each mode: which parameters are free, the residuals on the fit window
//! (and on a prefix of it, for the growing horizon), the report's residuals over fit ∪
//! validation, and how the fitted values become a `[friction]` table or an experiment.

use super::data::Dataset;
use super::free::{friction_rows, resolve, Free};
use super::lm::{self, Problem};
use super::prescribed::{PrescribedProblem, REPORT_STEPS_PER_SAMPLE, STEPS_PER_SAMPLE};
use super::reparam::Reparam;
use super::result::{Series, Stage};
use super::simulated::{with_values, SimulatedProblem};
use super::spec::ModelSpec;
use super::static_fit::{segments, StaticProblem};
use super::Fit;
use crate::experiment::Experiment;
use crate::model::input::Input;
use crate::scenario::SpecError;
use std::ops::Range;
use std::sync::Arc;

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
    /// The model's inequalities as the optimiser's coordinates.
    pub reparam: Reparam,
    /// What the set-up changed and why (a start moved onto an inequality's boundary).
    pub notes: Vec<String>,
    /// Problems on growing prefixes of the fit window, shortest first (the growing horizon;
    /// empty where the mode has no time axis).
    pub horizons: Vec<Box<dyn Problem>>,
}

/// Fewest samples in a horizon stage.
pub const MIN_HORIZON: usize = 200;

/// The fit's problems on [`horizon_windows`] of `w`, made by `problem`.
fn horizon_problems<P: Problem + 'static>(
    w: &Range<usize>,
    stages: usize,
    problem: impl Fn(Range<usize>) -> P,
) -> Vec<Box<dyn Problem>> {
    horizon_windows(w, stages).into_iter().map(|w| Box::new(problem(w)) as Box<dyn Problem>).collect()
}

/// The prefixes `n/2^h, …, n/2` of the window `w` (those with at least [`MIN_HORIZON`] samples).
pub fn horizon_windows(w: &Range<usize>, stages: usize) -> Vec<Range<usize>> {
    let n = w.len();
    (1..=stages.min(20))
        .rev()
        .map(|h| w.start..w.start + (n >> h))
        .filter(|r| r.len() >= MIN_HORIZON)
        .collect()
}

/// The model inequalities of `relations` as ratios of the free parameters; a start that breaks
/// one is moved onto its boundary (with a note).
fn constrain(
    free: &mut Free,
    rows: &[(String, crate::core::ParamSpec, f64)],
    relations: &[crate::core::params::Relation],
    m: &ModelSpec,
) -> (Reparam, Vec<String>) {
    let rp = Reparam::new(free, rows, relations, "friction.", &|p| m.bounds.contains_key(p));
    let notes = rp.repair(free);
    (rp, notes)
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

pub(super) fn static_setup(fit: &Fit, m: &ModelSpec, at: &str) -> Result<Setup, SpecError> {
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
    let mut free = resolve(m, at, &rows, &sensitive)?;
    let (reparam, notes) = constrain(&mut free, &rows, &model.relations(), m);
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
        reparam,
        notes,
        horizons: Vec::new(),
    })
}

pub(super) fn prescribed_setup(fit: &Fit, m: &ModelSpec, at: &str) -> Result<Setup, SpecError> {
    let table = friction_table(m, at)?;
    let (model, rows) = friction_rows(table, at)?;
    let d = &fit.data;
    let v = d.need("v", "prescribed-motion mode (or `x`, differentiated)")?;
    let f = d.need(fit.signal(), "prescribed-motion mode")?;
    let all_free: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
    let mut free = resolve(m, at, &rows, &all_free)?;
    let (reparam, notes) = constrain(&mut free, &rows, &model.relations(), m);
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
    let horizons = horizon_problems(&d.fit, fit.file.fit.horizons, |w| problem(w, STEPS_PER_SAMPLE));
    Ok(Setup {
        fitted: Box::new(friction_fitted(model.as_ref(), &values, &free.index)),
        model: model.name().to_string(),
        fit: Box::new(problem(d.fit.clone(), STEPS_PER_SAMPLE)),
        eval: Box::new(problem(span, REPORT_STEPS_PER_SAMPLE)),
        free,
        series,
        fd_step: fit.file.fit.rtol.sqrt().clamp(1e-7, 1e-3),
        stages: Vec::new(),
        reparam,
        notes,
        horizons,
    })
}

pub(super) fn simulation_setup(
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
    let relations = match e.document().get("friction").and_then(toml::Value::as_table) {
        Some(t) => friction_rows(t, at).map(|(model, _)| model.relations()).unwrap_or_default(),
        None => Vec::new(),
    };
    let (reparam, notes) = constrain(&mut free, &rows, &relations, m);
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
    let horizons = horizon_problems(&d.fit, fit.file.fit.horizons, |w| problem(w, STEPS_PER_SAMPLE));
    Ok(Setup {
        fitted: Box::new(move |p: &[f64]| Ok(with_values(&base, &paths, p)?.document().clone())),
        model: file.clone(),
        fit: Box::new(problem(d.fit.clone(), STEPS_PER_SAMPLE)),
        eval: Box::new(problem(span, REPORT_STEPS_PER_SAMPLE)),
        free,
        series,
        fd_step: rtol.sqrt().clamp(1e-7, 1e-3),
        stages,
        reparam,
        notes,
        horizons,
    })
}
