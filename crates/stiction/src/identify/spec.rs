//! The fit file: `[fit]` (mode and optimiser), `[data]` (the measurement) and one or more
//! `[[model]]`s (what is fitted, from where, within which bounds). Unknown keys are refused.

use super::data::DataSpec;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A whole fit file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FitFile {
    /// The fit settings.
    pub fit: FitSpec,
    /// The measurement.
    pub data: DataSpec,
    /// The models fitted (each on its own, compared in the report).
    #[serde(default)]
    pub model: Vec<ModelSpec>,
}

/// How the model's output is produced from the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Steady sliding pairs `(v, F)` against the model's steady curve `F_ss(v)`.
    Static,
    /// The measured motion drives the contact; the model's force is fitted to the measured one.
    Prescribed,
    /// A whole experiment is simulated; one of its columns is fitted to a measured signal.
    Simulation,
    /// The LuGre two-stage recipe: static curve from sliding, σ0 and σ1 from presliding
    /// after reversals, then a joint prescribed-motion refinement.
    LugreRecipe,
}

impl Mode {
    /// The name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Static => "static",
            Mode::Prescribed => "prescribed",
            Mode::Simulation => "simulation",
            Mode::LugreRecipe => "lugre_recipe",
        }
    }
}

/// `[fit]`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FitSpec {
    /// Name of the outputs (a plain file stem).
    pub name: String,
    /// What the fit is about.
    #[serde(default)]
    pub description: String,
    /// The fitting mode.
    pub mode: Mode,
    /// Simulation mode: the experiment file simulated (relative to the fit file).
    #[serde(default)]
    pub experiment: Option<String>,
    /// Simulation mode: the run's column compared with the data (default `x`).
    #[serde(default)]
    pub output: Option<String>,
    /// The data role fitted (default `f`; `x` in simulation mode).
    #[serde(default)]
    pub signal: Option<String>,
    /// Most Levenberg–Marquardt iterations per start.
    #[serde(default = "max_iter")]
    pub max_iter: usize,
    /// Largest change of a log parameter per step (`ln` units; 0.7 = a factor of 2), or of a
    /// linear one as a fraction of its value.
    #[serde(default = "max_step")]
    pub max_step: f64,
    /// Extra starts drawn by Latin hypercube inside the bounds (0: the given start only).
    #[serde(default)]
    pub multistart: usize,
    /// Seed of the Latin hypercube.
    #[serde(default = "seed")]
    pub seed: u64,
    /// Relative tolerance of the prescribed-motion integration.
    #[serde(default = "rtol")]
    pub rtol: f64,
    /// Jacobian by `"forward"` (default) or `"central"` differences (twice the evaluations,
    /// less integration noise), or `"frozen"`: forward differences that replay the current
    /// run's steps (no integration noise at all; for simulated fits with weakly visible
    /// parameters).
    #[serde(default)]
    pub jacobian: Jacobian,
    /// Jump along straight stretches of the optimiser's path (default `true`; `false`: plain
    /// Levenberg–Marquardt). See docs/identification.md, "Jumps along the path".
    #[serde(default = "yes")]
    pub jumps: bool,
    /// Static mode from a time series: how constant-velocity segments are found.
    #[serde(default)]
    pub segments: Option<SegmentSpec>,
    /// Simulation mode: start from an inverse-dynamics (equation-error) fit of the friction
    /// parameters (see [`super::inverse`]).
    #[serde(default)]
    pub inverse_dynamics: Option<InverseSpec>,
    /// Growing horizon (simulation and prescribed modes): fit the first `1/2^h`, then
    /// `1/2^(h−1)`, … of the fitting window, each stage starting where the last ended, before
    /// the whole window (default 3: an eighth, a quarter, a half; 0: the whole window at once).
    /// See docs/identification.md, "Growing horizon".
    #[serde(default = "three")]
    pub horizons: usize,
    /// Candidates explored around each start on the shortest horizon (default 7;
    /// 0: none): Latin-hypercube points within a factor 3 of the start (log coordinates; ±2×
    /// the value in linear ones), each fitted on the first horizon, the best two by the
    /// next horizon's cost carried on. See docs/identification.md, "Exploring the start".
    #[serde(default = "seven")]
    pub explore: usize,
}

fn seven() -> usize {
    7
}

/// `[fit.inverse_dynamics]`: the equation-error stage before a simulation fit.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InverseSpec {
    /// Samples in the window of the local polynomial that gives `v` and `a` (odd).
    pub window: usize,
    /// Its order (2 to 4).
    #[serde(default = "three")]
    pub order: usize,
    /// A longer window (odd, samples) for slow motion: taken wherever the `window`'s speed
    /// stays below `slow_below` within half of it (presliding and creep; see
    /// [`super::differentiate::two_window`]). Needs `slow_below`.
    #[serde(default)]
    pub slow_window: Option<usize>,
    /// The speed below which motion counts as slow [m/s].
    #[serde(default)]
    pub slow_below: Option<f64>,
}

fn three() -> usize {
    3
}

fn max_iter() -> usize {
    100
}
fn max_step() -> f64 {
    0.7
}
fn yes() -> bool {
    true
}
fn seed() -> u64 {
    1
}
fn rtol() -> f64 {
    1e-8
}

/// How the Jacobian is differenced.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Jacobian {
    /// Forward differences, step `sqrt(rtol)`.
    #[default]
    Forward,
    /// Central differences, step `rtol^(1/3)`.
    Central,
    /// Forward differences with step 1e-6 on the step grid of the run at the current point
    /// (simulation and prescribed modes; elsewhere plain forward differences): every
    /// difference quotient replays the same steps, so the column is the derivative of one
    /// discrete scheme, not the step-selection noise of two adaptive runs.
    Frozen,
}

/// `[fit.segments]`: steady sliding from a time series.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// Shortest segment kept [s].
    pub min_duration: f64,
    /// Largest relative deviation of `v` from the segment's mean.
    pub tolerance: f64,
    /// Slowest |v| of a sliding segment [m/s] (slower is taken as rest).
    #[serde(default)]
    pub min_speed: f64,
}

/// `[[model]]`: one model to fit.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Label in tables, file names and plots (a plain file stem).
    pub label: String,
    /// A `[friction]` section (static and prescribed modes; in simulation mode it replaces the
    /// experiment's). Its values are the start.
    #[serde(default)]
    pub friction: Option<toml::Table>,
    /// Parameter paths set free (`friction.sigma0`, `plant.m`); default: every friction
    /// parameter the mode can see.
    #[serde(default)]
    pub free: Vec<String>,
    /// Start values by path (over the section's values).
    #[serde(default)]
    pub start: BTreeMap<String, f64>,
    /// Bounds `[lo, hi]` by path (default: the parameter's allowed interval).
    #[serde(default)]
    pub bounds: BTreeMap<String, [f64; 2]>,
    /// Paths fitted in linear coordinates (default: log for positive parameters).
    #[serde(default)]
    pub linear: Vec<String>,
    /// Extra Latin-hypercube starts for this model (default: `fit.multistart`).
    #[serde(default)]
    pub multistart: Option<usize>,
}
