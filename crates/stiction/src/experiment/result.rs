//! [`RunResult`]: everything one run produced, as values. Its serialisation *is* the JSON
//! summary (`<run>.json`, schema in `docs/summary-schema.md`); the trajectory columns are
//! arrays in memory and carry only their name and unit into the summary.

use super::analyses::Analyses;
use crate::scenario::spec::ScenarioSpec;
use crate::sim::{Event, Status};
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;

/// Version of the summary layout; raised on any incompatible change.
pub const SCHEMA_VERSION: u32 = 2;

/// One run's results.
#[derive(Debug, Clone, Serialize)]
pub struct RunResult {
    /// Summary layout version ([`SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Version of the library that produced it.
    pub stiction_version: &'static str,
    /// Experiment name.
    pub experiment: String,
    /// Run label: the experiment name, or `name-variant`.
    pub run: String,
    /// What it shows.
    pub description: String,
    /// Where it comes from.
    pub source: String,
    /// How the run ended.
    #[serde(serialize_with = "status")]
    pub status: Status,
    /// Start time [s].
    pub t0: f64,
    /// End time asked for [s].
    pub t_end: f64,
    /// Time reached [s] (`t_end` unless the status says otherwise).
    pub t_reached: f64,
    /// State at `t_reached`.
    pub final_state: Vec<f64>,
    /// The name of each entry of `final_state` (the state columns: `x`, `v`, `z`, …).
    pub final_state_names: Vec<String>,
    /// Method and tolerances.
    pub solver: SolverInfo,
    /// Work done.
    pub stats: RunStats,
    /// The friction model and its resolved parameters.
    pub friction: FrictionInfo,
    /// The whole resolved experiment (every section with its defaults filled in).
    pub spec: ScenarioSpec,
    /// Remarks on the parameter set (e.g. LuGre passivity).
    pub warnings: Vec<String>,
    /// Located events.
    pub events: EventSummary,
    /// Every requested analysis, typed (see [`Analyses::get`]).
    pub analysis: Analyses,
    /// The recorded columns: `t`, the states, the outputs.
    pub columns: Vec<Column>,
    /// Files written for this run (empty when run from code without writing).
    pub files: Vec<String>,
}

/// Integration settings of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverInfo {
    /// Method name.
    pub method: &'static str,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Fixed or initial step [s].
    pub h: Option<f64>,
    /// Adaptive method run at a fixed step.
    pub fixed_step: bool,
}

/// Work done by a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunStats {
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected step attempts.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
    /// LU factorisations.
    pub lu_factorizations: u64,
    /// Wall time of the simulation and its analyses [s].
    pub wall_s: f64,
}

/// A value with its unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Quantity {
    /// Value.
    pub value: f64,
    /// Unit.
    pub unit: &'static str,
}

/// The friction model of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrictionInfo {
    /// Registry name.
    pub model: String,
    /// Resolved parameters by name.
    pub parameters: BTreeMap<String, Quantity>,
}

/// One located event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventRecord {
    /// Time [s].
    pub t: f64,
    /// Kind, e.g. `stick`, `slip`, `maximum`.
    pub kind: &'static str,
    /// Guard index in the system.
    pub index: usize,
}

/// The events of a run: counts of all, and the first ones kept.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventSummary {
    /// Events located.
    pub count: u64,
    /// Events by kind.
    pub by_kind: BTreeMap<&'static str, u64>,
    /// Events kept in `list` (the first ones).
    pub kept: usize,
    /// The kept events in time order.
    pub list: Vec<EventRecord>,
}

impl EventSummary {
    pub(crate) fn new(count: u64, kinds: &[(&'static str, u64)], events: &[Event]) -> Self {
        EventSummary {
            count,
            by_kind: kinds.iter().copied().collect(),
            kept: events.len(),
            list: events.iter().map(|e| EventRecord { t: e.t, kind: e.kind, index: e.index }).collect(),
        }
    }
}

/// One recorded column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Column {
    /// Name (`t`, a state or an output).
    pub name: String,
    /// Unit.
    pub unit: &'static str,
    /// Values, one per recorded instant (empty when the run streamed to files only).
    #[serde(skip)]
    pub values: Vec<f64>,
}

impl RunResult {
    /// Values of the column `name` (`t`, a state or an output), if recorded.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns.iter().find(|c| c.name == name).map(|c| c.values.as_slice())
    }
    /// The recorded times [s].
    pub fn t(&self) -> &[f64] {
        self.column("t").unwrap_or(&[])
    }
    /// The summary as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
    /// Times of the events of `kind` among the kept ones [s].
    pub fn event_times(&self, kind: &str) -> Vec<f64> {
        self.events.list.iter().filter(|e| e.kind == kind).map(|e| e.t).collect()
    }
}

fn status<S: Serializer>(s: &Status, ser: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Detail {
        #[serde(skip_serializing_if = "Option::is_none")]
        t: Option<f64>,
        #[serde(skip_serializing_if = "Option::is_none")]
        h: Option<f64>,
        #[serde(skip_serializing_if = "Option::is_none")]
        steps: Option<u64>,
        #[serde(skip_serializing_if = "Option::is_none")]
        count: Option<u32>,
    }
    #[derive(Serialize)]
    struct Out {
        name: &'static str,
        success: bool,
        detail: Option<Detail>,
    }
    let none = Detail { t: None, h: None, steps: None, count: None };
    let detail = match *s {
        Status::Success => None,
        Status::StepSizeTooSmall { t, h } => Some(Detail { t: Some(t), h: Some(h), ..none }),
        Status::NonFinite { t } | Status::StoppedByRecorder { t } | Status::StoppedByEvent { t } => {
            Some(Detail { t: Some(t), ..none })
        }
        Status::MaxSteps { t, steps } | Status::WallTime { t, steps } => {
            Some(Detail { t: Some(t), steps: Some(steps), ..none })
        }
        Status::EventChatter { t, count } => Some(Detail { t: Some(t), count: Some(count), ..none }),
    };
    Out { name: s.name(), success: s.is_success(), detail }.serialize(ser)
}
