//! Analyses behind one trait and one registry, as friction models are.
//!
//! An analysis is one file: its `[analysis.NAME]` section (a serde struct, unknown keys
//! refused), its checks against the built run, the crossings it needs located during the run,
//! and its typed, serialisable result. Adding one is that file, one line in [`ANALYSES`] and
//! one row in `docs/experiment-files.md`; the summary entry, the error paths and the listing
//! come from here.

mod breakaway;
mod energy;
mod extrema;
mod frf;
pub(crate) mod hunting;
mod limit_cycle;
mod period;
mod sampled_map;
mod sliding_stability;
mod stuck;

pub use breakaway::{Breakaway, BreakawayConfig, BreakawayResult};
pub use energy::{Energy, EnergyConfig, EnergyResult};
pub use extrema::{Extrema, ExtremaConfig, TurningPoint};
pub use frf::{Frf, FrfConfig, FrfResult};
pub use hunting::{Hunting, HuntingConfig, HuntingResult, Simulated};
pub use limit_cycle::{LimitCycle, LimitCycleConfig, LimitCycleResult, Multiplier};
pub use period::{Period, PeriodConfig, PeriodResult};
pub use sampled_map::{SampledMap, SampledMapConfig, SampledMapResult};
pub use sliding_stability::{SlidingStability, SlidingStabilityConfig, SlidingStabilityResult};
pub use stuck::{Stuck, StuckConfig, StuckResult};

use crate::analysis::crossings::{Crossing, Probe};
use crate::scenario::error::did_you_mean;
use crate::scenario::{Scenario, SpecError};
use crate::sim::Report;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::any::Any;
use std::sync::Arc;

/// What an analysis sees after the base run.
pub struct BaseRun<'a> {
    /// The run as built (spec, options, names, units).
    pub scenario: &'a Scenario,
    /// Status, statistics and final state of the base run.
    pub report: &'a Report,
    /// The crossings of this analysis's probes, one list per probe, in the order
    /// [`Analysis::prepare`] returned them.
    pub crossings: &'a [Vec<Crossing>],
    /// The located events of the run (the first 100 000 of them).
    pub events: &'a [crate::sim::Event],
    /// How many events there were in all (more than `events.len()` when truncated).
    pub event_count: u64,
}

/// One analysis: a section, checks, probes and a typed result.
pub trait Analysis: 'static {
    /// Key under `[analysis]`, e.g. `period` for `[analysis.period]`.
    const NAME: &'static str;
    /// One line: what it computes (for listings and docs).
    const DOC: &'static str;
    /// The section, parsed from `[analysis.NAME]` (use `deny_unknown_fields`).
    type Config: DeserializeOwned + Send + Sync + 'static;
    /// The typed result, serialised into the summary under `analysis.NAME`.
    type Output: Serialize + Send + Sync + 'static;
    /// Check the section against the built run (errors name the key relative to the
    /// section, e.g. `velocity`); return the level crossings to locate during the run.
    fn prepare(cfg: &Self::Config, sc: &Scenario) -> Result<Vec<Probe>, SpecError>;
    /// The result from the base run, or why there is none (e.g. too few cycles).
    fn evaluate(cfg: &Self::Config, run: &BaseRun<'_>) -> Result<Self::Output, String>;
    /// The result in one line for the console summary of `stiction run` (indented there),
    /// where it has one worth reading without the JSON; none by default.
    fn summary_line(_out: &Self::Output) -> Option<String> {
        None
    }
}

/// A registry line: the analysis's name and doc, and its erased preparation.
#[derive(Clone, Copy)]
pub struct Entry {
    /// Key under `[analysis]`.
    pub name: &'static str,
    /// One-line description.
    pub doc: &'static str,
    prepare: PrepareFn,
}

/// An analysis's section parsed and checked against a built run.
type PrepareFn = fn(&toml::Value, &Scenario) -> Result<Box<dyn Job>, SpecError>;

impl std::fmt::Debug for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "analysis `{}`", self.name)
    }
}

/// The registry line of `A`.
pub const fn entry<A: Analysis>() -> Entry {
    Entry { name: A::NAME, doc: A::DOC, prepare: prepare::<A> }
}

/// Every analysis an experiment file can request: the one place their names appear.
pub static ANALYSES: &[Entry] = &[
    entry::<Period>(),
    entry::<Breakaway>(),
    entry::<Extrema>(),
    entry::<Frf>(),
    entry::<SampledMap>(),
    entry::<Stuck>(),
    entry::<SlidingStability>(),
    entry::<LimitCycle>(),
    entry::<Energy>(),
    entry::<Hunting>(),
];

/// An analysis prepared for one run (its section parsed and checked).
pub trait Job: Send + Sync {
    /// Registry name.
    fn name(&self) -> &'static str;
    /// Crossings to locate during the base run.
    fn probes(&self) -> &[Probe];
    /// Compute the result.
    fn evaluate(&self, run: &BaseRun<'_>) -> AnalysisEntry;
}

struct Prepared<A: Analysis> {
    cfg: A::Config,
    probes: Vec<Probe>,
}

impl<A: Analysis> Job for Prepared<A> {
    fn name(&self) -> &'static str {
        A::NAME
    }
    fn probes(&self) -> &[Probe] {
        &self.probes
    }
    fn evaluate(&self, run: &BaseRun<'_>) -> AnalysisEntry {
        match A::evaluate(&self.cfg, run) {
            Ok(out) => AnalysisEntry {
                name: A::NAME,
                json: serde_json::to_value(&out).unwrap_or(serde_json::Value::Null),
                summary: A::summary_line(&out),
                value: Some(Arc::new(out)),
            },
            Err(reason) => AnalysisEntry {
                name: A::NAME,
                json: serde_json::json!({ "unavailable": reason }),
                summary: None,
                value: None,
            },
        }
    }
}

fn prepare<A: Analysis>(section: &toml::Value, sc: &Scenario) -> Result<Box<dyn Job>, SpecError> {
    let at = |e: SpecError| {
        let path = if e.path.is_empty() {
            format!("analysis.{}", A::NAME)
        } else {
            format!("analysis.{}.{}", A::NAME, e.path)
        };
        SpecError { path, ..e }
    };
    if !section.is_table() {
        return Err(SpecError::at(
            format!("analysis.{}", A::NAME),
            format!("must be a table `[analysis.{}]`, not a value", A::NAME),
        ));
    }
    let cfg: A::Config = section.clone().try_into().map_err(|e: toml::de::Error| {
        at(SpecError::at("", crate::scenario::error::with_suggestion(e.message())))
    })?;
    let probes = A::prepare(&cfg, sc).map_err(at)?;
    Ok(Box::new(Prepared::<A> { cfg, probes }))
}

/// Prepare every analysis of `[analysis]` for the built run `sc`, looking names up in
/// [`ANALYSES`] and then in `extra` (analyses a library user registered).
pub fn prepare_all(
    analysis: &toml::Table,
    sc: &Scenario,
    extra: &[Entry],
) -> Result<Vec<Box<dyn Job>>, SpecError> {
    let mut jobs = Vec::new();
    for (key, section) in analysis {
        let Some(e) = ANALYSES.iter().chain(extra).find(|e| e.name == key) else {
            let names: Vec<&str> = ANALYSES.iter().chain(extra).map(|e| e.name).collect();
            let hint = match key.as_str() {
                "period_velocity" => " (now `[analysis.period]` with `velocity = ...`)".to_string(),
                "breakaway_velocity" => " (now `[analysis.breakaway]` with `velocity = ...`)".to_string(),
                _ => did_you_mean(key, names.iter().copied()),
            };
            return Err(SpecError::at(
                format!("analysis.{key}"),
                format!("unknown analysis `{key}`; known: {}{hint}", names.join(", ")),
            ));
        };
        jobs.push((e.prepare)(section, sc)?);
    }
    Ok(jobs)
}

/// One analysis result: its name, its summary value and the typed value.
#[derive(Clone)]
pub struct AnalysisEntry {
    /// Registry name.
    pub name: &'static str,
    /// The result as it appears in the summary (`{"unavailable": reason}` without one).
    pub json: serde_json::Value,
    /// The result's console line ([`Analysis::summary_line`]).
    pub summary: Option<String>,
    value: Option<Arc<dyn Any + Send + Sync>>,
}

impl std::fmt::Debug for AnalysisEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.name, self.json)
    }
}

/// The analyses of a run, typed: `result.analyses.get::<PeriodResult>()`.
#[derive(Debug, Clone, Default)]
pub struct Analyses(pub Vec<AnalysisEntry>);

impl Analyses {
    /// The first result of type `T` (e.g. [`PeriodResult`]), if computed.
    pub fn get<T: Any>(&self) -> Option<&T> {
        self.0.iter().find_map(|e| e.value.as_deref().and_then(|v| v.downcast_ref::<T>()))
    }
    /// The summary value of the analysis named `name`.
    pub fn json(&self, name: &str) -> Option<&serde_json::Value> {
        self.0.iter().find(|e| e.name == name).map(|e| &e.json)
    }
    /// No analyses requested.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for Analyses {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for e in &self.0 {
            m.serialize_entry(e.name, &e.json)?;
        }
        m.end()
    }
}

pub(crate) use crate::scenario::positive;

/// The contact velocity state of the run, or an error naming the analysis.
pub(crate) fn velocity_index(sc: &Scenario, what: &str) -> Result<usize, SpecError> {
    sc.velocity_index
        .ok_or_else(|| SpecError::at("", format!("a kinematic plant has no velocity state for {what}")))
}

/// One line per analysis: name and description (for `stiction models`).
pub fn listing() -> String {
    ANALYSES.iter().map(|e| format!("  {:<12} {}\n", e.name, e.doc)).collect()
}
