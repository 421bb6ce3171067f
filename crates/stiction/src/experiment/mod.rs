//! The run API: an [`Experiment`] from a file, a TOML string or a spec value; any parameter
//! changed by its path ([`Experiment::with`]); [`Experiment::run`] returns a [`RunResult`]
//! with the trajectory as named columns, the events, the status, the statistics, the
//! resolved parameters, the warnings and every requested analysis as a typed value.
//!
//! ```
//! use stiction::{Experiment, analyses::PeriodResult};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/lugre_stick_slip.toml");
//! let result = Experiment::from_file(path)?
//!     .with("plant.k", 2.5)?              // spring [N/m]
//!     .with("friction.fs", 1.4)?          // static friction [N]
//!     .with("solver.rtol", 1e-7)?
//!     .run()?;
//! assert!(result.status.is_success());
//! let p = result.analysis.get::<PeriodResult>().expect("a steady stick-slip cycle");
//! assert!(p.steady.converged && p.steady.period_s > 1.0);
//! assert_eq!(result.column("v").unwrap().len(), result.t().len());
//! # Ok::<(), stiction::SpecError>(())
//! ```

pub mod analyses;
mod result;
mod run;
pub mod study;

pub use result::{
    Column, EventRecord, EventSummary, FrictionInfo, Quantity, RunResult, RunStats, SolverInfo,
    SCHEMA_VERSION,
};
pub use run::{Run, Simulated};

pub use crate::scenario::tables::Parameter;
use crate::scenario::{self, error::did_you_mean, RunSpec, SpecError};
use std::path::Path;

/// The value at the dotted `keys` of a document, if written.
fn lookup<'a>(doc: &'a toml::Table, keys: &[&str]) -> Option<&'a toml::Value> {
    keys[1..].iter().try_fold(doc.get(keys[0])?, |v, k| v.get(*k))
}

/// An experiment: the document of an experiment file, with the changes made from code.
#[derive(Debug, Clone)]
pub struct Experiment {
    doc: toml::Table,
    /// The file's text while unchanged (for line numbers in errors).
    src: Option<String>,
    /// The run [`run`](Self::run) runs: `None` for the base, or a variant's name.
    selected: Option<String>,
    /// Analyses registered by the user besides the built-in ones.
    extra: Vec<analyses::Entry>,
}

impl Experiment {
    /// Read an experiment file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SpecError> {
        let path = path.as_ref();
        Self::from_file_text(&scenario::read_text(path)?, path)
    }

    /// An experiment from the text of the file at `path`, already read (its data inputs
    /// resolve beside `path`).
    pub fn from_file_text(src: &str, path: &Path) -> Result<Self, SpecError> {
        let mut e = Self::from_toml(src)
            .map_err(|e| SpecError { message: format!("{}: {}", path.display(), e.message), ..e })?;
        if resolve_data_files(&mut e.doc, path.parent().unwrap_or(Path::new(""))) {
            e.src = None; // the document now differs from the text
        }
        Ok(e)
    }

    /// An experiment from the text of an experiment file.
    pub fn from_toml(src: &str) -> Result<Self, SpecError> {
        scenario::run_specs(src)?; // refuses a bad document early, with its lines
        let doc: toml::Table = toml::from_str(src).map_err(|e| SpecError::at("", e.message().to_string()))?;
        Ok(Experiment { doc, src: Some(src.to_string()), selected: None, extra: Vec::new() })
    }

    /// An experiment from a spec value (e.g. one built in code).
    pub fn from_spec(spec: &scenario::spec::ScenarioSpec) -> Result<Self, SpecError> {
        let doc = toml::Table::try_from(spec).map_err(|e| SpecError::at("", e.to_string()))?;
        Self::from_table(doc)
    }

    /// An experiment from a TOML document value.
    pub fn from_table(doc: toml::Table) -> Result<Self, SpecError> {
        let e = Experiment { doc, src: None, selected: None, extra: Vec::new() };
        e.specs()?;
        Ok(e)
    }

    /// Set the value at `path` — `section.key` (`plant.m`, `friction.sigma0`,
    /// `controller.ki`, `sampling.ts`, `initial.x`, `solver.rtol`, `analysis.period.velocity`),
    /// a per-element entry `friction.k[2]` (0-based), `variant.NAME.section.key`, or a whole
    /// section (`with("friction", table)`) — and
    /// check that the document still parses. Values are checked against their ranges when
    /// the run is built.
    pub fn with(mut self, path: &str, value: impl Into<toml::Value>) -> Result<Self, SpecError> {
        self.set(path, value)?;
        Ok(self)
    }

    /// [`with`](Self::with) in place.
    pub fn set(&mut self, path: &str, value: impl Into<toml::Value>) -> Result<(), SpecError> {
        let doc = self.changed(path, value.into())?;
        let text = toml::to_string(&doc).map_err(|e| SpecError::at(path, e.to_string()))?;
        scenario::run_specs(&text).map_err(|e| {
            let at = if e.path.is_empty() { path.to_string() } else { e.path };
            // lines of the rewritten document mean nothing to the caller
            let message = match e.message.strip_prefix("error at line ") {
                Some(rest) => rest.split_once(": ").map_or(e.message.clone(), |(_, m)| m.to_string()),
                None => e.message,
            };
            SpecError { path: at, line: None, message }
        })?;
        self.doc = doc;
        self.src = None;
        Ok(())
    }

    /// [`set`](Self::set) without checking that the document still parses: the check is left
    /// to the build (which names the field as well). For a study's points, whose paths were
    /// checked once on the first point: each check re-serialises and re-parses the document.
    pub fn set_unchecked(&mut self, path: &str, value: impl Into<toml::Value>) -> Result<(), SpecError> {
        self.doc = self.changed(path, value.into())?;
        self.src = None;
        Ok(())
    }

    /// The document with `path` set to `value` (resolving what the file leaves to defaults).
    fn changed(&self, path: &str, value: toml::Value) -> Result<toml::Table, SpecError> {
        let mut doc = self.doc.clone();
        let mut value = value;
        let keys: Vec<&str> = path.trim().split('.').map(str::trim).collect();
        let in_doc = lookup(&doc, &keys);
        let whole = matches!(value, toml::Value::Float(f) if f.fract() == 0.0);
        let section_absent = !doc.contains_key(keys[0]);
        // The resolved base answers what the file leaves to its defaults: a section it does not
        // write (no `[input]`: a zero constant) is written out resolved first, so `input.value`
        // sets that constant; a count it does not write (`sampling.delay`) stays an integer.
        if keys[0] != "variant" && (section_absent || (whole && in_doc.is_none())) {
            let base = scenario::run_specs(&self.text())?.swap_remove(0).spec;
            let resolved = toml::Table::try_from(&base).unwrap_or_default();
            if section_absent {
                if let Some(t @ toml::Value::Table(_)) = resolved.get(keys[0]) {
                    doc.insert(keys[0].to_string(), t.clone());
                }
            } else {
                value = scenario::keep_integer(lookup(&resolved, &keys), value);
            }
        }
        match (&keys[..], value) {
            // a whole section: `with("friction", table)`
            ([section], toml::Value::Table(t)) => {
                doc.insert(section.to_string(), toml::Value::Table(t));
            }
            (_, value) => scenario::set_path(&mut doc, path, value)?,
        }
        Ok(doc)
    }

    /// The document as changed so far (what `toml::to_string` writes as an experiment file).
    pub fn document(&self) -> &toml::Table {
        &self.doc
    }

    /// Apply `section.key=value` assignments (the CLI's `--set`; values in TOML syntax).
    pub fn with_assignments(mut self, assignments: &[String]) -> Result<Self, SpecError> {
        for a in assignments {
            let (path, raw) = a.split_once('=').ok_or_else(|| {
                SpecError::at("--set", format!("`{a}`: expected section.key=value, e.g. friction.fs=1.2"))
            })?;
            self.set(path, scenario::parse_value(raw))
                .map_err(|e| SpecError { message: format!("--set {a}: {}", e.message), ..e })?;
        }
        Ok(self)
    }

    /// Register an analysis of your own (`analyses::entry::<MyAnalysis>()`): its
    /// `[analysis.NAME]` section is then accepted and its typed result returned like a
    /// built-in one's.
    pub fn register(mut self, analysis: analyses::Entry) -> Self {
        self.extra.push(analysis);
        self
    }

    /// Make [`run`](Self::run) run the `[[variant]]` named `name` (`None`: the base run).
    pub fn variant(mut self, name: Option<&str>) -> Result<Self, SpecError> {
        if let Some(n) = name {
            let names = self.variant_names();
            if !names.iter().any(|v| v == n) {
                return Err(SpecError::at(
                    "variant",
                    format!(
                        "no [[variant]] named `{n}`; variants: {}{}",
                        if names.is_empty() { "none".into() } else { names.join(", ") },
                        did_you_mean(n, names.iter().map(String::as_str))
                    ),
                ));
            }
        }
        self.selected = name.map(String::from);
        Ok(self)
    }

    /// Names of the `[[variant]]`s, in file order.
    pub fn variant_names(&self) -> Vec<String> {
        let Some(toml::Value::Array(a)) = self.doc.get("variant") else { return Vec::new() };
        a.iter().filter_map(|v| v.get("name")?.as_str().map(String::from)).collect()
    }

    /// The document as it stands (TOML).
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.doc).unwrap_or_default()
    }

    fn text(&self) -> String {
        self.src.clone().unwrap_or_else(|| self.to_toml())
    }

    fn specs(&self) -> Result<Vec<RunSpec>, SpecError> {
        scenario::run_specs(&self.text())
    }

    fn build(&self, spec: &RunSpec, text: &str) -> Result<Run, SpecError> {
        let src = self.src.as_deref().filter(|s| *s == text);
        let scenario = spec.build(src)?;
        let analyses = analyses::prepare_all(&spec.spec.analysis, &scenario, &self.extra)
            .map_err(|e| spec.locate(e, src))?;
        Ok(Run { scenario, analyses })
    }

    /// Build every run: the base, then each variant (every value checked).
    pub fn runs(&self) -> Result<Vec<Run>, SpecError> {
        let text = self.text();
        scenario::run_specs(&text)?.iter().map(|s| self.build(s, &text)).collect()
    }

    /// Build the selected run (the base unless [`variant`](Self::variant) chose one).
    pub fn build_selected(&self) -> Result<Run, SpecError> {
        let (spec, text) = self.selected_spec()?;
        self.build(&spec, &text)
    }

    /// The spec of the selected run, and the document text it came from.
    fn selected_spec(&self) -> Result<(RunSpec, String), SpecError> {
        let text = self.text();
        let spec = scenario::run_specs(&text)?
            .into_iter()
            .find(|s| s.variant == self.selected)
            .ok_or_else(|| SpecError::at("variant", "the selected variant is gone"))?;
        Ok((spec, text))
    }

    /// The units of the selected run's columns (rotary plants: rad, rad/s, N·m).
    pub fn units(&self) -> Result<crate::core::units::UnitSystem, SpecError> {
        Ok(scenario::unit_system(&self.selected_spec()?.0.spec.plant))
    }

    /// Every numeric parameter of the selected run by path (for [`with`](Self::with)), with
    /// its unit, bounds, meaning and value: the plant, input, controller, reference,
    /// compensation, sampling and actuator tables, then the friction model's parameters.
    pub fn parameters(&self) -> Result<Vec<Parameter>, SpecError> {
        let (spec, _) = self.selected_spec()?;
        let mut out = scenario::tables::parameters(&spec.spec);
        // the signal tables serve every role and say `u`: each row gets its role's unit
        let units = scenario::unit_system(&spec.spec.plant);
        let controlled = spec.spec.controller.is_some();
        let velocity_ref =
            matches!(spec.spec.controller, Some(scenario::control_spec::ControllerSpec::PiVelocity(_)));
        for p in &mut out {
            let role = match p.path.split('.').next() {
                // open loop the applied force (a motor's voltage); with a controller a load
                Some("input") if controlled => "friction",
                Some("input") => "u",
                Some("reference") if velocity_ref => "v",
                Some("reference") => "x",
                _ => continue,
            };
            p.spec.unit = signal_unit(p.spec.unit, crate::core::units::unit_of(role, units));
        }
        let f = scenario::friction(&spec.spec.friction).map_err(|e| spec.locate(e, None))?;
        out.extend(f.params().into_iter().zip(f.values()).map(|(s, value)| Parameter {
            path: format!("friction.{}", s.name),
            spec: s,
            value,
        }));
        Ok(out)
    }

    /// Run the selected run, keeping its trajectory in memory.
    pub fn run(&self) -> Result<RunResult, SpecError> {
        Ok(self.build_selected()?.run())
    }

    /// Run every run (base and variants), keeping their trajectories in memory.
    pub fn run_all(&self) -> Result<Vec<RunResult>, SpecError> {
        Ok(self.runs()?.iter_mut().map(Run::run).collect())
    }
}

/// A signal table's unit (`u`, `u/s`) in the unit `base` of the signal's role.
fn signal_unit(unit: &'static str, base: &'static str) -> &'static str {
    match (unit, base) {
        ("u", b) => b,
        ("u/s", "N") => "N/s",
        ("u/s", "N*m") => "N*m/s",
        ("u/s", "V") => "V/s",
        ("u/s", "m") => "m/s",
        ("u/s", "rad") => "rad/s",
        ("u/s", "m/s") => "m/s^2",
        ("u/s", "rad/s") => "rad/s^2",
        (u, _) => u,
    }
}

/// Make the relative `file` of every `type = "data"` input or reference (base and variants)
/// relative to the experiment file's folder `dir`, as the file's reader would expect; true if
/// any was changed.
fn resolve_data_files(doc: &mut toml::Table, dir: &Path) -> bool {
    let mut changed = false;
    let mut fix = |t: &mut toml::Table| {
        for section in ["input", "reference"] {
            let Some(toml::Value::Table(s)) = t.get_mut(section) else { continue };
            if s.get("type").and_then(|v| v.as_str()) != Some("data") {
                continue;
            }
            if let Some(toml::Value::String(f)) = s.get_mut("file") {
                if Path::new(f.as_str()).is_relative() && !dir.as_os_str().is_empty() {
                    *f = dir.join(f.as_str()).display().to_string();
                    changed = true;
                }
            }
        }
    };
    fix(doc);
    if let Some(toml::Value::Array(vs)) = doc.get_mut("variant") {
        for v in vs {
            if let toml::Value::Table(t) = v {
                fix(t);
            }
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    #[test]
    fn signal_parameters_carry_their_roles_unit_not_u() {
        // regression: `input.value` was listed in `u` (the signal tables' placeholder)
        let open = "[experiment]\nname = \"c\"\nt_end = 1.0\n[plant]\ntype = \"mass\"\n[friction]\nmodel = \"coulomb\"\n\
                    [input]\ntype = \"ramp\"\nrate = 0.5\n";
        let unit = |src: &str, path: &str| {
            let e = super::Experiment::from_toml(src).unwrap();
            e.parameters().unwrap().into_iter().find(|p| p.path == path).unwrap().spec.unit
        };
        assert_eq!(unit(open, "input.offset"), "N");
        assert_eq!(unit(open, "input.rate"), "N/s");
        let pid = format!(
            "{open}[controller]\ntype = \"pid\"\nkp = 1.0\n[reference]\ntype = \"constant\"\nvalue = 1.0\n"
        );
        assert_eq!(unit(&pid, "input.offset"), "N", "with a controller the input is a load force");
        assert_eq!(unit(&pid, "reference.value"), "m");
        let pv = format!("{open}[controller]\ntype = \"pi_velocity\"\nkp = 1.0\n[reference]\ntype = \"constant\"\nvalue = 1.0\n");
        assert_eq!(unit(&pv, "reference.value"), "m/s", "a velocity loop's reference is a velocity");
    }
}
