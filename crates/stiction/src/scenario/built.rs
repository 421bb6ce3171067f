//! The built experiment, ready to integrate: [`Scenario`] (made by `build.rs` from a spec).

use super::spec::{OutputSpec, ScenarioSpec};
use crate::core::OdeSystem;
use crate::model::friction::FrictionModel;
use crate::sim::Options;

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
    /// Index of the position state (every plant's first state; the kinematic drive's `x`).
    pub position_index: usize,
    /// Resolved friction model name.
    pub friction_name: String,
    /// Resolved friction parameters `(name, value, unit)`.
    pub friction_params: Vec<(String, f64, &'static str)>,
    /// The friction law as built (for analyses that need the law itself: describing
    /// functions, steady sliding, stored energy), so that none builds it again from the spec.
    pub friction: Box<dyn FrictionModel>,
    /// Remarks on the parameter set (e.g. LuGre passivity).
    pub warnings: Vec<String>,
    /// Output settings.
    pub output: OutputSpec,
    /// The spec this run was built from (analyses that rebuild it, e.g. the FRF).
    pub spec: ScenarioSpec,
}
