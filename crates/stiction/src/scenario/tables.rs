//! Every parameter table an experiment file uses, by section and type: for `stiction
//! params` and for listing a run's numeric parameters by path (`Experiment::parameters`).

use super::control_spec::*;
use super::spec::{InputSpec, PlantSpec, ScenarioSpec};
use crate::core::table::{format_rows, ParamTable};
use crate::core::ParamSpec;
use crate::model::input::{ConstantParams, PointToPointParams, RampParams, SineParams, StepParams};
use crate::model::plant::{DcMotorParams, FirstOrderDriveParams, MassParams, StickSlipRigParams};

/// One table: its section, its `type` (empty for untyped sections) and its rows.
pub struct Table {
    /// Section, e.g. `plant`.
    pub section: &'static str,
    /// Value of `type` selecting it (empty for `[sampling]`, `[actuator]`).
    pub kind: &'static str,
    /// The entries with their defaults.
    pub rows: Vec<(ParamSpec, Option<f64>)>,
    /// Which entries are optional.
    pub optional: Vec<bool>,
}

fn table<T: ParamTable>(section: &'static str, kind: &'static str) -> Table {
    Table { section, kind, rows: T::listing_rows(), optional: T::optional() }
}

/// Every table, in file order. (Friction models are listed by `stiction models`.)
pub fn all() -> Vec<Table> {
    vec![
        table::<MassParams>("plant", "mass"),
        table::<StickSlipRigParams>("plant", "stick_slip_rig"),
        table::<FirstOrderDriveParams>("plant", "first_order_drive"),
        table::<DcMotorParams>("plant", "dc_motor"),
        table::<ConstantParams>("input / reference", "constant"),
        table::<StepParams>("input / reference", "step"),
        table::<RampParams>("input / reference", "ramp"),
        table::<SineParams>("input / reference", "sine"),
        table::<PointToPointParams>("input / reference", "point_to_point"),
        table::<PidParams>("controller", "pid"),
        table::<ResetIntegralParams>("controller", "reset_integral"),
        table::<PiVelocityParams>("controller", "pi_velocity"),
        table::<RelaySmcParams>("controller", "relay_smc"),
        table::<TerminalSmcParams>("controller", "terminal_smc"),
        table::<TimeOptimalSmcParams>("controller", "time_optimal_smc"),
        table::<FeedforwardParams>("compensation", "feedforward"),
        table::<DisturbanceObserverParams>("compensation", "disturbance_observer"),
        table::<FrictionObserverParams>("compensation", "friction_observer"),
        table::<LugreObserverParams>("compensation", "lugre_observer"),
        table::<SamplingSpec>("sampling", ""),
        table::<ActuatorSpec>("actuator", ""),
    ]
}

/// The listing of `stiction params`.
pub fn listing() -> String {
    let mut s = String::new();
    for t in all() {
        let head = if t.kind.is_empty() {
            format!("[{}]", t.section)
        } else {
            format!("[{}] type = \"{}\"", t.section, t.kind)
        };
        s += &format!("{head}\n{}", format_rows(&t.rows, &t.optional));
    }
    s += "[input] type = \"pwl\"\n    points           = [[t, u], ...]  piecewise-linear, times strictly increasing\n";
    s
}

/// One numeric parameter of a run: its path, spec and value.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Path for `Experiment::with`, e.g. `plant.m`.
    pub path: String,
    /// Name, unit, bounds, meaning.
    pub spec: ParamSpec,
    /// Value in the run.
    pub value: f64,
}

fn input_rows(i: &InputSpec) -> Vec<(ParamSpec, f64)> {
    match i {
        InputSpec::Constant(p) => p.rows(),
        InputSpec::Step(p) => p.rows(),
        InputSpec::Ramp(p) => p.rows(),
        InputSpec::Sine(p) => p.rows(),
        InputSpec::Pwl { .. } | InputSpec::Multisine { .. } | InputSpec::Data { .. } => Vec::new(),
        InputSpec::PointToPoint(p) => p.rows(),
    }
}

/// The tabled numeric parameters of a spec (plant, input, controller, compensation,
/// reference, sampling, actuator) by path. Friction parameters come from the built model.
pub fn parameters(spec: &ScenarioSpec) -> Vec<Parameter> {
    let mut out = Vec::new();
    let mut push = |section: &str, rows: Vec<(ParamSpec, f64)>| {
        out.extend(rows.into_iter().map(|(s, v)| Parameter {
            path: format!("{section}.{}", s.name),
            spec: s,
            value: v,
        }));
    };
    push(
        "plant",
        match &spec.plant {
            PlantSpec::Mass(p) => p.rows(),
            PlantSpec::StickSlipRig(p) => p.rows(),
            PlantSpec::FirstOrderDrive(p) => p.rows(),
            PlantSpec::DcMotor(p) => p.rows(),
            PlantSpec::Kinematic {} => Vec::new(),
        },
    );
    push("input", input_rows(&spec.input));
    if let Some(c) = &spec.controller {
        push(
            "controller",
            match c {
                ControllerSpec::Pid(p) => p.rows(),
                ControllerSpec::ResetIntegral(p) => p.rows(),
                ControllerSpec::PiVelocity(p) => p.rows(),
                ControllerSpec::RelaySmc(p) => p.rows(),
                ControllerSpec::TerminalSmc(p) => p.rows(),
                ControllerSpec::TimeOptimalSmc(p) => p.rows(),
            },
        );
        push("reference", input_rows(&spec.reference));
    }
    if let Some(c) = &spec.compensation {
        push(
            "compensation",
            match c {
                CompensationSpec::None => Vec::new(),
                CompensationSpec::Feedforward(p) => p.rows(),
                CompensationSpec::DisturbanceObserver(p) => p.rows(),
                CompensationSpec::FrictionObserver(p) => p.rows(),
                CompensationSpec::LugreObserver(p) => p.rows(),
            },
        );
    }
    if let Some(s) = &spec.sampling {
        push("sampling", s.rows());
    }
    push("actuator", spec.actuator.rows());
    out
}
