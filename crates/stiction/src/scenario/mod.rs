//! Experiment files: [`spec::ScenarioSpec`] (TOML, typed) → [`Scenario`] (runnable).
//!
//! Model names live in one place, the friction registry (`model::friction::registry`): the
//! spec names a model by its registry name and its parameters by the names of the model's
//! own `ParamSpec` table, so file keys, error messages, `stiction models` and identification
//! vectors all come from one table.

pub mod build;
pub mod chart;
pub mod control_spec;
pub mod error;
pub mod merge;
mod run;
pub mod spec;

pub use error::SpecError;
pub use run::{run, Breakaway, Outcome};

use crate::core::OdeSystem;
use crate::sim::Options;
use spec::{AnalysisSpec, OutputSpec, ScenarioSpec};

/// One runnable experiment (the base or one variant of a file).
pub struct Scenario {
    /// Experiment name.
    pub name: String,
    /// Run label: the experiment name, or `name-variant`.
    pub label: String,
    /// What it shows.
    pub description: String,
    /// Where it comes from.
    pub source: String,
    /// The system to integrate.
    pub system: Box<dyn OdeSystem + Send>,
    /// Initial state.
    pub x0: Vec<f64>,
    /// Start time [s].
    pub t0: f64,
    /// End time [s].
    pub t_end: f64,
    /// Solver options.
    pub options: Options,
    /// Units of the columns (translation, rotation, DC motor with voltage input).
    pub units: crate::core::units::UnitSystem,
    /// Index of the contact velocity state (none for a kinematic plant).
    pub velocity_index: Option<usize>,
    /// Resolved friction model name.
    pub friction_name: String,
    /// Resolved friction parameters `(name, value, unit)`.
    pub friction_params: Vec<(String, f64, &'static str)>,
    /// Remarks on the parameter set (e.g. LuGre passivity).
    pub warnings: Vec<String>,
    /// Analyses requested.
    pub analysis: AnalysisSpec,
    /// Output settings.
    pub output: OutputSpec,
    /// The spec this run was built from (analyses that rebuild it, e.g. the FRF).
    pub spec: ScenarioSpec,
}

fn byte_to_line(src: &str, byte: usize) -> usize {
    src[..byte.min(src.len())].matches('\n').count() + 1
}

fn toml_error(src: &str, e: toml::de::Error, context: &str) -> SpecError {
    let line = e.span().map(|s| byte_to_line(src, s.start));
    let msg = error::with_suggestion(e.message());
    // Name the field when the error points at a `key = value` line (type errors).
    let field = line.and_then(|l| error::path_at_line(src, l));
    let path = match (context.is_empty(), field) {
        (false, _) => context.to_string(),
        (true, Some(f)) if !msg.starts_with("unknown field") => f,
        _ => String::new(),
    };
    let mut err = SpecError::at(path, msg);
    if err.path.is_empty() {
        err.message = match line {
            Some(l) => format!("error at line {l}: {}", err.message),
            None => err.message,
        };
    } else {
        err.line = line;
    }
    err
}

/// Apply `section.key=value` overrides (values in TOML syntax: `1.2`, `"lugre"`, `true`;
/// a bare word is taken as a string) to the document text, returning the new text.
pub fn with_overrides(src: &str, overrides: &[String]) -> Result<String, SpecError> {
    if overrides.is_empty() {
        return Ok(src.to_string());
    }
    let mut doc: toml::Table = toml::from_str(src).map_err(|e| toml_error(src, e, ""))?;
    for o in overrides {
        let (path, raw) = o.split_once('=').ok_or_else(|| {
            SpecError::at("--set", format!("`{o}`: expected section.key=value, e.g. friction.fs=1.2"))
        })?;
        let value: toml::Value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.trim().to_string()));
        let keys: Vec<&str> = path.trim().split('.').collect();
        let mut table = &mut doc;
        for k in &keys[..keys.len() - 1] {
            let entry = table.entry(k.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = entry
                .as_table_mut()
                .ok_or_else(|| SpecError::at(path.trim(), format!("`{k}` is not a section")))?;
        }
        table.insert(keys[keys.len() - 1].to_string(), value);
    }
    toml::to_string(&doc).map_err(|e| SpecError::at("--set", e.to_string()))
}

/// Parse and build every run of an experiment file: the base, then each `[[variant]]`.
pub fn parse(src: &str) -> Result<Vec<Scenario>, SpecError> {
    if src.trim().is_empty() {
        return Err(SpecError::at("", "the experiment file is empty; `stiction new NAME` writes a starter"));
    }
    let spec: ScenarioSpec = toml::from_str(src).map_err(|e| toml_error(src, e, ""))?;
    let mut runs = vec![build::build(&spec, spec.experiment.name.clone()).map_err(|e| e.locate(Some(src)))?];
    if !spec.variant.is_empty() {
        let doc: toml::Table = toml::from_str(src).map_err(|e| toml_error(src, e, ""))?;
        let variants = doc.get("variant").and_then(|v| v.as_array()).cloned().unwrap_or_default();
        for (k, v) in variants.iter().enumerate() {
            let name = &spec.variant[k].name;
            let ctx = format!("variant[{k}] `{name}`");
            let table = v.as_table().ok_or_else(|| SpecError::at(ctx.clone(), "must be a table"))?;
            let merged = merge::apply(&doc, table);
            let vs: ScenarioSpec = toml::Value::Table(merged).try_into().map_err(|e: toml::de::Error| {
                SpecError::at(ctx.clone(), error::with_suggestion(e.message()))
            })?;
            let label = format!("{}-{name}", spec.experiment.name);
            let run = build::build(&vs, label)
                .map_err(|e| SpecError::at(format!("{ctx}: {}", e.path), e.message))?;
            runs.push(run);
        }
    }
    Ok(runs)
}

/// Read a text file; non-UTF-8 (binary) content is refused with a message.
pub fn read_text(path: &std::path::Path) -> Result<String, SpecError> {
    let bytes =
        std::fs::read(path).map_err(|e| SpecError::at("", format!("cannot read {}: {e}", path.display())))?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        SpecError::at("", format!("{} is not UTF-8 text (byte {at}): not an experiment file", path.display()))
    })
}

/// Read and parse an experiment file, with `section.key=value` overrides.
pub fn load(path: &std::path::Path, overrides: &[String]) -> Result<Vec<Scenario>, SpecError> {
    parse(&with_overrides(&read_text(path)?, overrides)?).map_err(|mut e| {
        if !overrides.is_empty() {
            e.line = None; // lines of the rewritten document would not match the file
        }
        e
    })
}

/// Read and parse a chart file.
pub fn load_chart(path: &std::path::Path) -> Result<chart::Chart, SpecError> {
    chart::Chart::parse(&read_text(path)?)
}
