//! Studies: any experiment swept over any of its parameters by path.
//!
//! ```toml
//! [study]
//! name = "hunting_kp_ki"
//! base = "../experiments/lugre_pid_hunting.toml"   # relative to the study file
//! sampling = "grid"                                # grid | points | lhs
//! metrics = ["analysis.period.period_s", "analysis.period.amplitude", "final.x"]
//! [set]                                            # fixed changes, by path
//! "experiment.t_end" = 300.0
//! [[axis]]
//! path = "controller.kp"
//! from = 1.0
//! to = 6.0
//! n = 11                                           # or values = [...], log = true
//! ```
//!
//! Each point is the base with `[set]` and the axis values applied through
//! [`Experiment::with`], run without keeping its trajectory, and reduced to its metrics:
//! dotted paths into the run's summary (`analysis.NAME.key`, `stats.accepted_steps`,
//! `t_reached`, …) or `final.COLUMN` for a final state. A point that cannot be built or whose
//! run fails is a row with its status, never an abort. Points run in parallel (rayon) and come
//! back in point order whatever the thread count; `Shard`s slice them for job arrays.

use super::Experiment;
use crate::analysis::sweep::Shard;
use crate::core::seeded::{fnv1a, latin_hypercube};
use crate::scenario::{error::toml_message, read_text, SpecError};
use crate::sim::NullRecorder;
use rayon::prelude::*;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Name, base, sampling, metrics.
    pub study: StudyHead,
    /// Fixed changes of the base by path.
    #[serde(default)]
    pub set: toml::Table,
    /// The swept parameters.
    pub axis: Vec<AxisSpec>,
    /// Outputs.
    #[serde(default)]
    pub output: StudyOutput,
}

/// `[study]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyHead {
    /// Name (file stem).
    pub name: String,
    /// What it shows.
    #[serde(default)]
    pub description: String,
    /// The base experiment file, relative to the study file.
    pub base: PathBuf,
    /// A `[[variant]]` of the base to sweep instead of its base run.
    #[serde(default)]
    pub variant: Option<String>,
    /// How the axes make points.
    #[serde(default)]
    pub sampling: Design,
    /// Points of a Latin hypercube.
    #[serde(default)]
    pub n: Option<usize>,
    /// Seed of the Latin hypercube.
    #[serde(default)]
    pub seed: u64,
    /// Metrics: paths into the run summary, or `final.COLUMN`.
    pub metrics: Vec<String>,
}

/// How axes make points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Design {
    /// Every combination (the first axis varies fastest).
    #[default]
    Grid,
    /// The axes' values side by side (all of one length).
    Points,
    /// A Latin hypercube of `n` points over the axes' ranges (`log` axes in log space).
    Lhs,
}

/// One `[[axis]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// Parameter path, e.g. `friction.fs`.
    pub path: String,
    /// Explicit values.
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    /// First value of a range.
    #[serde(default)]
    pub from: Option<f64>,
    /// Last value of a range.
    #[serde(default)]
    pub to: Option<f64>,
    /// Number of values of a range.
    #[serde(default)]
    pub n: Option<usize>,
    /// Geometric spacing.
    #[serde(default)]
    pub log: bool,
}

/// `[output]` of a study.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyOutput {
    /// Plot formats: `png`, `svg`.
    #[serde(default)]
    pub plots: Vec<crate::scenario::spec::PlotFormat>,
    /// Table formats besides the CSV: `parquet` (feature `parquet`; numbers as Float64,
    /// labels and the status as UTF-8).
    #[serde(default)]
    pub formats: Vec<crate::scenario::spec::DataFormat>,
}

/// A metric value.
#[derive(Debug, Clone, PartialEq)]
pub enum Metric {
    /// A number (booleans as 0/1; `NaN` where the run gave none).
    Num(f64),
    /// A label (e.g. a class).
    Text(String),
}

/// One evaluated point.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Point index.
    pub index: usize,
    /// Axis values.
    pub x: Vec<f64>,
    /// Metric values, in the order of `study.metrics`.
    pub metrics: Vec<Metric>,
    /// `success`, a numerical status, or `spec_error`.
    pub status: String,
    /// Why, for a point that failed.
    pub message: String,
}

/// Most points of one study.
const MAX_POINTS: usize = 10_000_000;

/// A checked study, ready to run.
#[derive(Debug, Clone)]
pub struct Study {
    /// The spec.
    pub spec: StudySpec,
    /// The base with `[set]` applied.
    pub base: Experiment,
    /// The points: axis values per point.
    pub points: Vec<Vec<f64>>,
    /// Values of each axis (grid and points designs), for plots.
    pub axes: Vec<Vec<f64>>,
    /// FNV-1a hash of the study text, the base text and the variant: shards of another study
    /// or base are refused by `merge`.
    pub hash: String,
    /// The unit of each column (`""` where none is known), in the order of [`Study::columns`].
    pub units: Vec<String>,
}

fn axis_values(k: usize, a: &AxisSpec) -> Result<Vec<f64>, SpecError> {
    let at = |key: &str| format!("axis[{k}].{key}");
    let v = match (&a.values, a.from, a.to, a.n) {
        (Some(v), None, None, None) => v.clone(),
        (None, Some(from), Some(to), Some(n)) => {
            if n == 0 || n > MAX_POINTS {
                return Err(SpecError::at(
                    at("n"),
                    format!("value {n} is out of range: allowed [1, {MAX_POINTS}]"),
                ));
            }
            if a.log && !(from > 0.0 && to > 0.0) {
                return Err(SpecError::at(at("from"), "a log axis needs from > 0 and to > 0"));
            }
            crate::analysis::sweep::Axis::new(&a.path, from, to, n, a.log).values
        }
        _ => {
            return Err(SpecError::at(
                format!("axis[{k}]"),
                "give either `values = [...]` or `from`, `to`, `n`",
            ))
        }
    };
    if v.is_empty() {
        return Err(SpecError::at(at("values"), "no values"));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(SpecError::at(at("values"), format!("value {} at {i} is not finite", v[i])));
    }
    Ok(v)
}

impl Study {
    /// Read a study file; its base is found relative to it.
    pub fn load(path: &Path) -> Result<Study, SpecError> {
        let text = read_text(path)?;
        Study::parse(&text, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parse a study's text, with `dir` the folder its base path is relative to.
    pub fn parse(text: &str, dir: &Path) -> Result<Study, SpecError> {
        let spec: StudySpec =
            toml::from_str(text).map_err(|e| SpecError::at("", toml_message(text, &e)).locate(Some(text)))?;
        crate::scenario::error::check_stem("study.name", &spec.study.name)?;
        let base_path = dir.join(&spec.study.base);
        let base_text = read_text(&base_path).map_err(|e| SpecError::at("study.base", e.message))?;
        // as from its file (read once, for the hash too), so its data inputs resolve beside it
        let mut base = Experiment::from_file_text(&base_text, &base_path)
            .map_err(|e| SpecError::at(format!("study.base: {}", e.path), e.message))?
            .variant(spec.study.variant.as_deref())?;
        for (path, value) in &spec.set {
            base.set(path, value.clone()).map_err(|e| SpecError::at(format!("set.{path}"), e.message))?;
        }
        if spec.axis.is_empty() {
            return Err(SpecError::at("axis", "a study needs at least one [[axis]]"));
        }
        crate::scenario::spec::check_parquet("output.formats", &spec.output.formats)?;
        let axes: Vec<Vec<f64>> =
            spec.axis.iter().enumerate().map(|(k, a)| axis_values(k, a)).collect::<Result<_, _>>()?;
        let points = design(&spec, &axes)?;
        if spec.study.metrics.is_empty() {
            return Err(SpecError::at("study.metrics", "name at least one metric, e.g. \"t_reached\""));
        }
        // every axis must be a path the base takes, checked on the first point
        let mut probe = base.clone();
        for (a, v) in spec.axis.iter().zip(&points[0]) {
            probe.set(&a.path, *v).map_err(|e| SpecError::at(format!("axis `{}`", a.path), e.message))?;
        }
        let variant = spec.study.variant.clone().unwrap_or_default();
        let hash = fnv1a(&[text.as_bytes(), base_text.as_bytes(), variant.as_bytes()]);
        let units = column_units(&spec, &base);
        Ok(Study { spec, base, points, axes, hash, units })
    }

    /// The CSV header: the [`columns`](Self::columns) with their units, `plant.m [kg]`,
    /// `final.x [m]`, `analysis.period.period_s [s]`; a column whose unit is not known (a
    /// label, the index, the status) keeps its bare name.
    pub fn header(&self) -> Vec<String> {
        self.columns().iter().zip(&self.units).map(|(c, u)| crate::core::units::with_unit(c, u)).collect()
    }

    /// Column names of a row: `index`, the axis paths, the metrics, `status`.
    pub fn columns(&self) -> Vec<String> {
        std::iter::once("index".to_string())
            .chain(self.spec.axis.iter().map(|a| a.path.clone()))
            .chain(self.spec.study.metrics.iter().cloned())
            .chain(["status".to_string()])
            .collect()
    }

    /// Evaluate point `i`.
    pub fn evaluate(&self, i: usize) -> Row {
        let x = self.points[i].clone();
        let fail = |status: &str, message: String| Row {
            index: i,
            x: x.clone(),
            metrics: vec![Metric::Num(f64::NAN); self.spec.study.metrics.len()],
            status: status.into(),
            message,
        };
        let mut e = self.base.clone();
        // the paths were checked on the first point (`parse`); the build checks the values
        for (a, v) in self.spec.axis.iter().zip(&x) {
            if let Err(err) = e.set_unchecked(&a.path, *v) {
                return fail("spec_error", err.to_string());
            }
        }
        let mut run = match e.build_selected() {
            Ok(r) => r,
            Err(err) => return fail("spec_error", err.to_string()),
        };
        run.scenario.options.sampling = crate::sim::Sampling::None; // metrics need no rows
        let result = run.execute(&mut NullRecorder);
        // the whole summary (spec, up to 1e5 events) is serialised only for a metric outside
        // the analyses and the final states, and then once per point
        let mut json = None;
        let metrics = self.spec.study.metrics.iter().map(|m| metric(&mut json, &result, m)).collect();
        let message = if result.status.is_success() { String::new() } else { format!("{:?}", result.status) };
        Row { index: i, x, metrics, status: result.status.name().into(), message }
    }

    /// Evaluate every point (or one shard's) in parallel, in point order; `tick` once a point.
    pub fn run(&self, shard: Option<Shard>, tick: impl Fn() + Sync) -> Vec<Row> {
        self.run_points(self.owned(shard), tick)
    }

    /// The points of `shard` (all without one), in order.
    fn owned(&self, shard: Option<Shard>) -> Vec<usize> {
        (0..self.points.len()).filter(|&i| shard.is_none_or(|s| s.owns(i))).collect()
    }

    /// Points per chunk of [`run_chunked`](Self::run_chunked) that keep every thread busy:
    /// 16 per thread.
    pub fn default_chunk() -> usize {
        16 * rayon::current_num_threads().max(1)
    }

    /// [`run`](Self::run) streamed: `sink` gets the rows `chunk` points at a time (at least
    /// one) in point order, so memory is bounded by a chunk, not by the study; the first
    /// error of `sink` ends the sweep and is returned.
    pub fn run_chunked<E>(
        &self,
        shard: Option<Shard>,
        chunk: usize,
        tick: impl Fn() + Sync,
        mut sink: impl FnMut(Vec<Row>) -> Result<(), E>,
    ) -> Result<(), E> {
        for c in self.owned(shard).chunks(chunk.max(1)) {
            sink(self.run_points(c.to_vec(), &tick))?;
        }
        Ok(())
    }

    /// Evaluate the points `idx` in parallel, in the order given (a chunk of a distributed
    /// sweep: each row depends on its point alone, so any split gives the same rows).
    pub fn run_points(&self, idx: Vec<usize>, tick: impl Fn() + Sync) -> Vec<Row> {
        idx.into_par_iter()
            .map(|i| {
                let r = self.evaluate(i);
                tick();
                r
            })
            .collect()
    }
}

/// Units of `index`, the axes (the parameter tables' unit, else a column's for `initial.*`),
/// the metrics (the summary schema's) and `status`.
fn column_units(spec: &StudySpec, base: &Experiment) -> Vec<String> {
    use crate::core::units::summary_unit;
    let units = base.units().unwrap_or_default();
    let params = base.parameters().unwrap_or_default();
    let axis = |path: &str| {
        params
            .iter()
            .find(|p| p.path == path)
            .map_or_else(|| summary_unit(path, units).to_string(), |p| p.spec.unit.to_string())
    };
    std::iter::once(String::new())
        .chain(spec.axis.iter().map(|a| axis(&a.path)))
        .chain(spec.study.metrics.iter().map(|m| summary_unit(m, units).to_string()))
        .chain([String::new()])
        .collect()
}

fn metric(json: &mut Option<serde_json::Value>, r: &super::RunResult, path: &str) -> Metric {
    if let Some(col) = path.strip_prefix("final.") {
        let i = r.columns.iter().skip(1).position(|c| c.name == col);
        return Metric::Num(i.and_then(|i| r.final_state.get(i)).copied().unwrap_or(f64::NAN));
    }
    let mut keys = path.split('.');
    let root = match (keys.clone().next(), keys.clone().nth(1)) {
        (Some("analysis"), Some(name)) => {
            keys.nth(1);
            r.analysis.json(name)
        }
        _ => Some(&*json.get_or_insert_with(|| serde_json::to_value(r).unwrap_or_default())),
    };
    let v = root.and_then(|root| {
        keys.try_fold(root, |v, k| match v {
            serde_json::Value::Array(a) => k.parse::<usize>().ok().and_then(|i| a.get(i)),
            _ => v.get(k),
        })
    });
    match v {
        Some(serde_json::Value::Number(n)) => Metric::Num(n.as_f64().unwrap_or(f64::NAN)),
        Some(serde_json::Value::Bool(b)) => Metric::Num(f64::from(u8::from(*b))),
        Some(serde_json::Value::String(s)) => Metric::Text(s.clone()),
        // a named object (the status) is its name
        Some(serde_json::Value::Object(o)) if o.get("name").is_some_and(|n| n.is_string()) => {
            Metric::Text(o["name"].as_str().unwrap_or_default().to_string())
        }
        _ => Metric::Num(f64::NAN),
    }
}

fn design(spec: &StudySpec, axes: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, SpecError> {
    let h = &spec.study;
    let pts: Vec<Vec<f64>> = match h.sampling {
        Design::Grid => {
            let total =
                axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.len()).filter(|&n| n <= MAX_POINTS));
            let total =
                total.ok_or_else(|| SpecError::at("axis", format!("more than {MAX_POINTS} points")))?;
            (0..total)
                .map(|mut i| {
                    axes.iter()
                        .map(|a| {
                            let v = a[i % a.len()];
                            i /= a.len();
                            v
                        })
                        .collect()
                })
                .collect()
        }
        Design::Points => {
            let n = axes[0].len();
            if axes.iter().any(|a| a.len() != n) {
                return Err(SpecError::at("axis", "sampling = \"points\" needs axes of one length"));
            }
            (0..n).map(|i| axes.iter().map(|a| a[i]).collect()).collect()
        }
        Design::Lhs => {
            let n = h.n.filter(|&n| n > 0 && n <= MAX_POINTS).ok_or_else(|| {
                SpecError::at("study.n", format!("sampling = \"lhs\" needs n in [1, {MAX_POINTS}]"))
            })?;
            let ranges: Vec<(f64, f64, bool)> =
                spec.axis.iter().zip(axes).map(|(a, v)| (v[0], v[v.len() - 1], a.log)).collect();
            latin_hypercube(&ranges, n, h.seed)
        }
    };
    Ok(pts)
}
