//! Experiment files: [`spec::ScenarioSpec`] (TOML, typed) → [`Scenario`] (runnable).
//!
//! Model names live in one place, the friction registry (`model::friction::registry`): the
//! spec names a model by its registry name and its parameters by the names of the model's
//! own `ParamSpec` table, so file keys, error messages, `stiction models` and identification
//! vectors all come from one table.

mod build;
mod built;
pub mod chart;
mod chart_boundaries;
mod chart_eval;
mod control_build;
pub mod control_spec;
pub mod data_file;
mod data_mat;
pub mod error;
mod files;
mod mat5;
pub(crate) mod merge;
mod sanity;
pub(crate) mod signal;
pub mod spec;
pub mod tables;

// what the layers above may build from a spec of their own (a fit's friction table, a variant
// per FRF frequency); the built Scenario holds its parts (`Scenario::friction`, `fresh_system`)
pub use build::unit_system;
pub(crate) use build::{build as build_spec, friction, plant, positive};
pub use built::Scenario;
pub(crate) use error::byte_to_line;
pub use error::SpecError;
pub use files::{read_capped, read_text, MAX_TEXT_BYTES};

use spec::ScenarioSpec;

fn toml_error(src: &str, e: toml::de::Error, context: &str) -> SpecError {
    let line = e.span().map(|s| byte_to_line(src, s.start));
    let msg = error::toml_message(src, &e);
    // Name the field when the error points at a `key = value` line (type errors).
    let field = line.and_then(|l| error::path_at_line(src, l));
    let path = match (context.is_empty(), field) {
        (false, _) => context.to_string(),
        (true, Some(f)) if !msg.starts_with("unknown field") => f,
        _ => String::new(),
    };
    let mut err = SpecError::at(path, msg);
    if err.path.is_empty() {
        // no field to name: the line leads the message (and is in `line` for callers)
        err.message = match line {
            Some(l) => format!("error at line {l}: {}", err.message),
            None => err.message,
        };
    }
    err.line = line;
    err
}

/// Set the value at a dotted `path` of a TOML document: `section.key`, a per-element array
/// entry `friction.k[2]` (0-based), and `variant.NAME.section.key` inside the `[[variant]]`
/// named NAME. Missing sections are created (`sampling.ts` adds `[sampling]`); whether the
/// key exists is for the typed parse to say.
pub fn set_path(doc: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), SpecError> {
    let path = path.trim();
    let mut keys: Vec<&str> = path.split('.').map(str::trim).collect();
    if keys.len() < 2 || keys.iter().any(|k| k.is_empty()) {
        return Err(SpecError::at(
            path,
            "expected a path `section.key`, e.g. `friction.fs` or `friction.k[2]`",
        ));
    }
    let mut table = doc;
    if keys[0] == "variant" {
        let name = keys[1];
        let variants = table.get_mut("variant").and_then(|v| v.as_array_mut());
        let names: Vec<String> = variants
            .as_ref()
            .map(|a| a.iter().filter_map(|v| v.get("name")?.as_str().map(String::from)).collect())
            .unwrap_or_default();
        let found = variants
            .and_then(|a| a.iter_mut().find(|v| v.get("name").and_then(|n| n.as_str()) == Some(name)));
        let Some(toml::Value::Table(t)) = found else {
            return Err(SpecError::at(
                path,
                format!(
                    "no [[variant]] named `{name}`; variants: {}{}",
                    if names.is_empty() { "none".to_string() } else { names.join(", ") },
                    error::did_you_mean(name, names.iter().map(String::as_str))
                ),
            ));
        };
        table = t;
        keys.drain(..2);
        if keys.len() < 2 {
            return Err(SpecError::at(path, "expected `variant.NAME.section.key`"));
        }
    }
    let (last, sections) = keys.split_last().expect("at least two keys");
    for k in sections {
        let entry = table.entry(k.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = entry.as_table_mut().ok_or_else(|| SpecError::at(path, format!("`{k}` is not a section")))?;
    }
    match last.strip_suffix(']').and_then(|l| l.split_once('[')) {
        Some((name, idx)) => {
            let i: usize = idx
                .trim()
                .parse()
                .map_err(|_| SpecError::at(path, format!("index `{idx}` is not a non-negative integer")))?;
            let Some(toml::Value::Array(a)) = table.get_mut(name) else {
                return Err(SpecError::at(
                    path,
                    format!(
                        "`{name}` is not given as an array here; set the whole array, e.g. `{name} = [...]`"
                    ),
                ));
            };
            let n = a.len();
            let slot = a.get_mut(i).ok_or_else(|| {
                SpecError::at(
                    path,
                    format!("index {i} is out of range: the array has {n} elements (0-based)"),
                )
            })?;
            *slot = value;
        }
        None => {
            let value = keep_integer(table.get(*last), value);
            table.insert(last.to_string(), value);
        }
    }
    Ok(())
}

/// A whole number given for a key that holds an integer (a count: `sampling.delay`) is that
/// integer, so numeric sweeps and fits can set counts too; any other value is kept.
pub(crate) fn keep_integer(current: Option<&toml::Value>, value: toml::Value) -> toml::Value {
    match (current, value) {
        (Some(toml::Value::Integer(_)), toml::Value::Float(f)) if f.fract() == 0.0 && f.abs() < 9e15 => {
            toml::Value::Integer(f as i64)
        }
        (_, v) => v,
    }
}

/// A value written in TOML syntax (`1.2`, `"lugre"`, `true`, `[1, 2]`); a bare word is a
/// string.
pub fn parse_value(raw: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.trim().to_string()))
}

/// One run of a file before it is built: its spec, its label, and the context that prefixes
/// its error paths (empty for the base, `variant[k] \`name\`` for a variant).
pub struct RunSpec {
    /// The merged spec.
    pub spec: ScenarioSpec,
    /// Run label.
    pub label: String,
    /// Variant name (`None` for the base run).
    pub variant: Option<String>,
    /// Error context.
    pub context: String,
}

impl RunSpec {
    /// Build it; errors carry the context and, for the base run, the line in `src`.
    pub fn build(&self, src: Option<&str>) -> Result<Scenario, SpecError> {
        build::build(&self.spec, self.label.clone()).map_err(|e| self.locate(e, src))
    }
    /// Prefix an error with the run's context (variants) or find its line (the base).
    pub fn locate(&self, e: SpecError, src: Option<&str>) -> SpecError {
        if self.context.is_empty() {
            e.locate(src)
        } else {
            SpecError::at(format!("{}: {}", self.context, e.path), e.message)
        }
    }
}

/// The specs of every run of an experiment file: the base, then each `[[variant]]`.
pub fn run_specs(src: &str) -> Result<Vec<RunSpec>, SpecError> {
    if src.trim().is_empty() {
        return Err(SpecError::at("", "the experiment file is empty; `stiction new NAME` writes a starter"));
    }
    let spec: ScenarioSpec = toml::from_str(src).map_err(|e| toml_error(src, e, ""))?;
    error::check_stem("experiment.name", &spec.experiment.name).map_err(|e| e.locate(Some(src)))?;
    let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (k, v) in spec.variant.iter().enumerate() {
        error::check_stem(&format!("variant[{k}].name"), &v.name)?;
        if let Some(&j) = seen.get(v.name.as_str()) {
            return Err(SpecError::at(
                format!("variant[{k}].name"),
                format!(
                    "`{}` is also the name of variant[{j}]: the runs would overwrite each other's files",
                    v.name
                ),
            ));
        }
        seen.insert(&v.name, k);
    }
    let mut out = Vec::with_capacity(spec.variant.len() + 1);
    if !spec.variant.is_empty() {
        let doc: toml::Table = toml::from_str(src).map_err(|e| toml_error(src, e, ""))?;
        let mut doc = doc;
        // the base without its variants: merging each variant into a base that still held all
        // of them made validation quadratic (4000 variants took 24 s)
        let variants = match doc.remove("variant") {
            Some(toml::Value::Array(a)) => a,
            _ => Vec::new(),
        };
        for (k, v) in variants.iter().enumerate() {
            let name = &spec.variant[k].name;
            let ctx = format!("variant[{k}] `{name}`");
            let table = v.as_table().ok_or_else(|| SpecError::at(ctx.clone(), "must be a table"))?;
            let merged = merge::apply(&doc, table);
            let vs: ScenarioSpec = toml::Value::Table(merged).try_into().map_err(|e: toml::de::Error| {
                SpecError::at(ctx.clone(), error::with_suggestion(e.message()))
            })?;
            let label = format!("{}-{name}", spec.experiment.name);
            out.push(RunSpec { spec: vs, label, variant: Some(name.clone()), context: ctx });
        }
    }
    let label = spec.experiment.name.clone();
    out.insert(0, RunSpec { spec, label, variant: None, context: String::new() });
    Ok(out)
}

/// Parse and build every run of an experiment file: the base, then each `[[variant]]`.
pub fn parse(src: &str) -> Result<Vec<Scenario>, SpecError> {
    run_specs(src)?.iter().map(|r| r.build(Some(src))).collect()
}

impl Scenario {
    /// A fresh copy of the built system, in its initial discrete modes, for another run of the
    /// same experiment (shooting's map evaluations, the energy books): built again from the
    /// spec here, the one place that builds.
    pub fn fresh_system(&self) -> Result<Box<dyn crate::core::OdeSystem + Send>, SpecError> {
        build::build(&self.spec, self.label.clone()).map(|s| s.system)
    }

    /// [`Scenario::fresh_system`] as a function that owns what it needs (for a map evaluated
    /// on other threads).
    pub fn system_maker(
        &self,
    ) -> impl Fn() -> Result<Box<dyn crate::core::OdeSystem + Send>, String> + Send + Sync {
        let (spec, label) = (self.spec.clone(), self.label.clone());
        move || build::build(&spec, label.clone()).map(|s| s.system).map_err(|e| e.to_string())
    }
}

/// Read and parse a chart file.
pub fn load_chart(path: &std::path::Path) -> Result<chart::Chart, SpecError> {
    chart::Chart::parse(&read_text(path)?)
}
