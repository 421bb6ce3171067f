//! The experiment file: a typed TOML spec (`deny_unknown_fields` everywhere but the friction
//! parameters, which are checked against the model's own parameter table).

use crate::model::input::{ConstantParams, PointToPointParams, RampParams, SineParams, StepParams};
use crate::model::plant::{DcMotorParams, FirstOrderDriveParams, MassParams, StickSlipRigParams};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A whole experiment file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Name, time span, description.
    pub experiment: ExperimentSpec,
    /// The mechanics.
    pub plant: PlantSpec,
    /// The friction law and its parameters.
    pub friction: FrictionSpec,
    /// Treatment of set-valued friction at rest (default exact).
    #[serde(default)]
    pub treatment: TreatmentSpec,
    /// Applied force/torque (or prescribed velocity for a `kinematic` plant).
    #[serde(default)]
    pub input: InputSpec,
    /// Initial state.
    #[serde(default)]
    pub initial: InitialSpec,
    /// Feedback law (absent: open loop).
    #[serde(default)]
    pub controller: Option<super::control_spec::ControllerSpec>,
    /// Friction compensation added to the feedback law.
    #[serde(default)]
    pub compensation: Option<super::control_spec::CompensationSpec>,
    /// Position (or velocity, for PI velocity control) reference.
    #[serde(default)]
    pub reference: InputSpec,
    /// Digital controller: sample period, delay, encoder.
    #[serde(default)]
    pub sampling: Option<super::control_spec::SamplingSpec>,
    /// Actuator limits.
    #[serde(default)]
    pub actuator: super::control_spec::ActuatorSpec,
    /// Integration method and tolerances.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Sampling, formats, plots.
    #[serde(default)]
    pub output: OutputSpec,
    /// Analyses computed on the run: `[analysis.NAME]` sections, each parsed and checked by
    /// its registered analysis (`experiment::analyses`).
    #[serde(default)]
    pub analysis: toml::Table,
    /// Further runs, each overriding parts of the base (merged before parsing).
    #[serde(default, skip_serializing)]
    pub variant: Vec<VariantSpec>,
}

/// `[experiment]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentSpec {
    /// Name (output folder and file stem).
    pub name: String,
    /// What the experiment shows.
    #[serde(default)]
    pub description: String,
    /// Where it comes from.
    #[serde(default)]
    pub source: String,
    /// Start time [s].
    #[serde(default)]
    pub t0: f64,
    /// End time [s].
    pub t_end: f64,
}

/// `[plant]`, tagged by `type`; each type's keys are its parameter table
/// (`model::plant::*Params`).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum PlantSpec {
    /// `m ẍ = u − F − k x`.
    Mass(MassParams),
    /// `m ẍ = k (y0 + vp t − x) + u − F` (LuGre paper Figs. 5-6).
    StickSlipRig(StickSlipRigParams),
    /// `J ẇ + D w + F = u` (lecture).
    FirstOrderDrive(FirstOrderDriveParams),
    /// Brushed DC motor, voltage input (dissertation, seeds/001).
    DcMotor(DcMotorParams),
    /// No mechanics: the input is the prescribed velocity [m/s].
    Kinematic {},
}

/// `[friction]`: `model = "<registry name>"`, `elements = N` for Maxwell-slip/GMS, and the
/// model's parameters by name (scalars, or arrays for per-element parameters). Missing
/// parameters take the registry defaults.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct FrictionSpec {
    /// Registry name.
    pub model: String,
    /// Number of elements (Maxwell-slip, GMS).
    #[serde(default)]
    pub elements: Option<usize>,
    /// Parameters by name.
    #[serde(flatten)]
    pub params: BTreeMap<String, ParamValue>,
}

/// A parameter value: a scalar or a per-element array.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// One number.
    Scalar(f64),
    /// One number per element.
    Array(Vec<f64>),
}

/// `[treatment]`, tagged by `type`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum TreatmentSpec {
    /// Exact stick/slip switching (default).
    #[default]
    Exact,
    /// `tanh(v/eps)` regularisation, `eps` [m/s].
    Tanh {
        /// Velocity scale [m/s].
        eps: f64,
    },
    /// Karnopp band `|v| < dv` [m/s].
    Karnopp {
        /// Band half-width [m/s].
        dv: f64,
    },
    /// Plain `sgn(v)` map (naive).
    Sign,
}

/// A signal of time, tagged by `type`: `[input]` (force [N], or velocity [m/s] for a
/// kinematic plant) and `[reference]` (position [m]) share it; each type's keys are its
/// parameter table (`model::input::*Params`).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum InputSpec {
    /// `u = value`.
    Constant(ConstantParams),
    /// Jump from `before` to `after` at `at`.
    Step(StepParams),
    /// `offset + rate·max(0, t − start)`.
    Ramp(RampParams),
    /// `offset + amplitude·sin(omega t + phase)`.
    Sine(SineParams),
    /// Piecewise-linear through `[[t, u], …]`.
    Pwl {
        /// Points `[t, u]`.
        points: Vec<[f64; 2]>,
    },
    /// Quintic point-to-point move `from` → `to` over `[start, start + duration]`.
    PointToPoint(PointToPointParams),
    /// A measured signal: column `column` of the CSV/TSV `file` (relative to the experiment
    /// file) over its time column `t`, times `scale`, linear or held (ZOH) between samples
    /// and constant outside them.
    Data {
        /// The data file.
        file: String,
        /// Time column [s].
        #[serde(default = "time_column")]
        t: String,
        /// Value column.
        column: String,
        /// Factor into the signal's unit.
        #[serde(default = "unit_scale")]
        scale: f64,
        /// `linear` (default) or `zoh`.
        #[serde(default)]
        interpolation: Interpolation,
        /// Field delimiter (default from the extension).
        #[serde(default)]
        delimiter: Option<String>,
    },
    /// `offset + Σ amplitudes[k]·sin(omegas[k] t + phases[k])` (identification excitation).
    Multisine {
        /// Amplitudes.
        amplitudes: Vec<f64>,
        /// Angular frequencies [rad/s].
        omegas: Vec<f64>,
        /// Phases [rad] (default zero).
        #[serde(default)]
        phases: Option<Vec<f64>>,
        /// Offset.
        #[serde(default)]
        offset: f64,
    },
}

fn time_column() -> String {
    "t".into()
}
fn unit_scale() -> f64 {
    1.0
}

/// Between the samples of a data signal.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Straight lines between samples.
    #[default]
    Linear,
    /// Each sample held until the next (zero-order hold).
    Zoh,
}

impl Default for InputSpec {
    fn default() -> Self {
        InputSpec::Constant(ConstantParams::default())
    }
}

/// `[initial]`. Keys other than `x`, `v`, `z` name controller and compensator states
/// (e.g. `integral_e`), checked against the built system.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
pub struct InitialSpec {
    /// Position [m or rad].
    #[serde(default)]
    pub x: f64,
    /// Velocity [m/s or rad/s] (ignored by a kinematic plant).
    #[serde(default)]
    pub v: f64,
    /// Internal friction states (default zeros).
    #[serde(default)]
    pub z: Option<Vec<f64>>,
    /// Controller and compensator states by name.
    #[serde(flatten)]
    pub states: BTreeMap<String, f64>,
}

/// `[solver]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    /// `euler`, `heun`, `rk4`, `bs3`, `dp5`, `ros34pw2` (default).
    #[serde(default = "default_method")]
    pub method: String,
    /// Relative tolerance.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Absolute tolerance.
    #[serde(default = "default_atol")]
    pub atol: f64,
    /// Fixed step (fixed-step methods) or initial step [s].
    #[serde(default)]
    pub h: Option<f64>,
    /// Run an adaptive method at the fixed step `h`.
    #[serde(default)]
    pub fixed_step: bool,
    /// Largest step [s].
    #[serde(default)]
    pub h_max: Option<f64>,
    /// Step budget.
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
    /// Wall-clock budget [s]: the run ends with status `wall_time` when it is spent.
    #[serde(default)]
    pub max_wall_s: Option<f64>,
    /// Step-size controller of adaptive methods: `integral` (default) or `pi`.
    #[serde(default)]
    pub step_control: StepControlSpec,
}

/// `solver.step_control`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StepControlSpec {
    /// The elementary controller.
    #[default]
    Integral,
    /// Gustafsson's PI controller.
    Pi,
    /// Gustafsson's predictive controller (as in RODAS).
    Predictive,
}

fn default_method() -> String {
    "ros34pw2".into()
}
fn default_rtol() -> f64 {
    1e-8
}
fn default_atol() -> f64 {
    1e-10
}
fn default_max_steps() -> u64 {
    50_000_000
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            method: default_method(),
            rtol: default_rtol(),
            atol: default_atol(),
            h: None,
            fixed_step: false,
            h_max: None,
            max_steps: default_max_steps(),
            max_wall_s: None,
            step_control: StepControlSpec::Integral,
        }
    }
}

/// `[output]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Output interval [s]; absent: every accepted step (plus both sides of each event).
    #[serde(default)]
    pub interval: Option<f64>,
    /// Output at exactly these instants [s] (ascending, within the run), instead of an
    /// interval.
    #[serde(default)]
    pub times: Option<Vec<f64>>,
    /// No rows before this time [s] (the run itself starts at `t0`).
    #[serde(default)]
    pub t_start: Option<f64>,
    /// Data formats: `csv`, `json`, `parquet`.
    #[serde(default = "default_formats")]
    pub formats: Vec<DataFormat>,
    /// Plot formats: `png`, `svg`.
    #[serde(default)]
    pub plots: Vec<PlotFormat>,
    /// Plots to draw (default: time series of the states and friction, and the phase portrait).
    #[serde(default)]
    pub plot: Vec<PlotSpec>,
}

fn default_formats() -> Vec<DataFormat> {
    vec![DataFormat::Csv, DataFormat::Json]
}

/// A data format of `output.formats`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DataFormat {
    /// Comma-separated values, streamed.
    Csv,
    /// The JSON summary.
    Json,
    /// Apache Parquet (cargo feature `parquet`).
    Parquet,
}

/// A plot format of `output.plots`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PlotFormat {
    /// Raster.
    Png,
    /// Vector.
    Svg,
}

impl PlotFormat {
    /// File extension.
    pub fn ext(self) -> &'static str {
        match self {
            PlotFormat::Png => "png",
            PlotFormat::Svg => "svg",
        }
    }
}

/// Refuse Parquet in a build without it (at validation, not after a run left files behind).
pub fn check_parquet(path: &str, formats: &[DataFormat]) -> Result<(), super::SpecError> {
    if formats.contains(&DataFormat::Parquet) && !cfg!(feature = "parquet") {
        return Err(super::SpecError::at(
            path,
            "`parquet`: this build has no Parquet support (rebuild with `--features parquet`)",
        ));
    }
    Ok(())
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            interval: None,
            times: None,
            t_start: None,
            formats: default_formats(),
            plots: Vec::new(),
            plot: Vec::new(),
        }
    }
}

/// One `[[output.plot]]`: `y` columns against column `x`, one panel per entry of `y`; an
/// entry that is a list overlays its columns in one panel (`y = [["x", "r"], "u"]`: position
/// with its reference, then the control).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// File stem.
    pub name: String,
    /// Column on the horizontal axis (`t`, a state or an output).
    #[serde(default = "default_x")]
    pub x: String,
    /// Panels: a column, or a list of columns drawn in one panel.
    pub y: Vec<PanelColumns>,
    /// Vertical range of a panel, by the panel's first column: `ylim = { u = [-2, 2] }`
    /// (lines are clipped to it, e.g. a control spike at t = 0).
    #[serde(default)]
    pub ylim: BTreeMap<String, [f64; 2]>,
    /// Panels (by their first column) drawn on a logarithmic axis (values <= 0 left out).
    #[serde(default)]
    pub logy: Vec<String>,
    /// A logarithmic horizontal axis (values <= 0 left out).
    #[serde(default)]
    pub logx: bool,
}

/// One panel of a [`PlotSpec`]: a column, or several overlaid.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum PanelColumns {
    /// One column.
    One(String),
    /// Columns overlaid in one panel.
    Many(Vec<String>),
}

impl PanelColumns {
    /// The panel's columns, first one first.
    pub fn columns(&self) -> &[String] {
        match self {
            PanelColumns::One(c) => std::slice::from_ref(c),
            PanelColumns::Many(c) => c,
        }
    }
}

fn default_x() -> String {
    "t".into()
}

/// One `[[variant]]`: a name and sections that override the base (see `merge`).
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct VariantSpec {
    /// Variant name (file stem suffix).
    pub name: String,
    /// Overriding sections.
    #[serde(flatten)]
    pub sections: BTreeMap<String, toml::Value>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parquet_is_refused_at_validation_exactly_when_the_build_lacks_it() {
        let r = check_parquet("output.formats", &[DataFormat::Csv, DataFormat::Parquet]);
        assert_eq!(r.is_ok(), cfg!(feature = "parquet"), "{r:?}");
        assert!(check_parquet("output.formats", &[DataFormat::Csv, DataFormat::Json]).is_ok());
        let e = toml::from_str::<OutputSpec>("formats = [\"csv\", \"xml\"]").unwrap_err().to_string();
        assert!(e.contains("unknown variant `xml`") && e.contains("parquet"), "{e}");
    }
}
