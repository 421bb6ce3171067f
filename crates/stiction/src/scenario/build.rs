//! `ScenarioSpec` → runnable [`Scenario`]: every value checked, every error naming its field.

use super::error::{did_you_mean, param_err, SpecError};
use super::signal::signal;
use super::spec::*;
use super::Scenario;
use crate::core::OdeSystem;
use crate::model::friction::registry::{self, Entry};
use crate::model::friction::FrictionModel;
use crate::model::kinematic::KinematicDrive;
use crate::model::plant::{DcMotor, FirstOrderDrive, Mass, Plant, StickSlipRig};
use crate::model::stick_slip::Treatment;
use crate::model::system::FrictionSystem;
use crate::sim::{Options, Sampling};
use crate::solve::{Method, Tolerance};

/// A positive finite number at `path`, or the error naming it.
pub(crate) fn positive(path: &str, v: f64) -> Result<f64, SpecError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SpecError::at(path, format!("value {v} is out of range: allowed (0, inf)")))
    }
}

fn finite(path: &str, v: f64) -> Result<f64, SpecError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SpecError::at(path, format!("value {v} is not a finite number")))
    }
}

/// Most elements of a Maxwell-slip/GMS model accepted from a file.
const MAX_ELEMENTS: usize = 10_000;

/// Resolve `[friction]` through the registry.
pub fn friction(spec: &FrictionSpec) -> Result<Box<dyn FrictionModel>, SpecError> {
    let entry: &Entry = registry::find(&spec.model).ok_or_else(|| {
        SpecError::at(
            "friction.model",
            format!(
                "unknown friction model `{}`; known models: {}{}",
                spec.model,
                registry::names().join(", "),
                did_you_mean(&spec.model, registry::names())
            ),
        )
    })?;
    let default = (entry.default)();
    let default_n = default.n_switches();
    let array_len = spec.params.values().find_map(|v| match v {
        ParamValue::Array(a) => Some(a.len()),
        _ => None,
    });
    let n = match (entry.has_elements, spec.elements, array_len) {
        (false, Some(_), _) => {
            return Err(SpecError::at("friction.elements", format!("model `{}` has no elements", entry.name)))
        }
        (true, Some(n), _) | (true, None, Some(n)) if n == 0 || n > MAX_ELEMENTS => {
            return Err(SpecError::at(
                "friction.elements",
                format!("value {n} is out of range: allowed [1, {MAX_ELEMENTS}]"),
            ))
        }
        (true, Some(n), _) => n,
        (true, None, Some(n)) => n,
        _ => default_n,
    };
    let specs = (entry.spec)(n);
    let base = |s: &str| s.trim_end_matches(|c: char| c.is_ascii_digit()).to_string();
    // The per-element bases (`k`, `w`): the names one more element adds.
    let element_bases: Vec<String> = if entry.has_elements {
        let names: Vec<String> = specs.iter().map(|s| s.name.clone()).collect();
        (entry.spec)(n + 1).iter().filter(|s| !names.contains(&s.name)).map(|s| base(&s.name)).collect()
    } else {
        Vec::new()
    };
    // Defaults by name: every scalar parameter (e.g. `sigma2`) and, with the default element
    // count, the element parameters; other element counts need their arrays given.
    let (dspecs, dvalues) = (default.params(), default.values());
    let mut values: Vec<f64> = specs
        .iter()
        .map(|s| {
            let element = element_bases.contains(&base(&s.name));
            let d = dspecs.iter().position(|d| d.name == s.name).map(|i| dvalues[i]);
            if element && n != default_n {
                f64::NAN
            } else {
                d.unwrap_or(f64::NAN)
            }
        })
        .collect();
    for (key, value) in &spec.params {
        let path = format!("friction.{key}");
        // NaN marks a missing value below: an explicit NaN (or inf) is refused here by name
        let bad = match value {
            ParamValue::Scalar(v) => (!v.is_finite()).then_some(*v),
            ParamValue::Array(a) => a.iter().copied().find(|v| !v.is_finite()),
        };
        if let Some(v) = bad {
            return Err(SpecError::at(path, format!("value {v} is not a finite number")));
        }
        match value {
            ParamValue::Scalar(v) => {
                let Some(i) = specs.iter().position(|s| &s.name == key) else {
                    let names: Vec<&str> =
                        specs.iter().map(|s| s.name.as_str()).chain(["model", "elements"]).collect();
                    return Err(SpecError::at(
                        path,
                        format!(
                            "unknown parameter `{key}` of model `{}`; its parameters: {}{}",
                            entry.name,
                            names[..names.len() - 2].join(", "),
                            did_you_mean(key, names.iter().copied())
                        ),
                    ));
                };
                values[i] = *v;
            }
            ParamValue::Array(a) => {
                let idx: Vec<usize> = (0..specs.len())
                    .filter(|&i| entry.has_elements && base(&specs[i].name) == *key)
                    .collect();
                if idx.is_empty() {
                    return Err(SpecError::at(path, format!("`{key}` takes one number, not an array")));
                }
                if a.len() != idx.len() {
                    return Err(SpecError::at(
                        path,
                        format!(
                            "array of length {} for {} elements (all per-element arrays must match)",
                            a.len(),
                            idx.len()
                        ),
                    ));
                }
                for (j, i) in idx.into_iter().enumerate() {
                    values[i] = a[j];
                }
            }
        }
    }
    if let Some(i) = values.iter().position(|v| v.is_nan()) {
        return Err(SpecError::at(
            format!("friction.{}", base(&specs[i].name)),
            format!(
                "missing: `{}` with {n} elements needs every per-element array ({})",
                entry.name, specs[i].doc
            ),
        ));
    }
    (entry.build)(n, &values).map_err(|e| param_err("friction", e))
}

fn treatment(t: &TreatmentSpec) -> Result<Treatment, SpecError> {
    Ok(match t {
        TreatmentSpec::Exact => Treatment::Exact,
        TreatmentSpec::Tanh { eps } => Treatment::Tanh { eps: positive("treatment.eps", *eps)? },
        TreatmentSpec::Karnopp { dv } => Treatment::Karnopp { dv: positive("treatment.dv", *dv)? },
        TreatmentSpec::Sign => Treatment::Sign,
    })
}

pub(crate) fn plant(p: &PlantSpec) -> Result<Option<Box<dyn Plant>>, SpecError> {
    let e = |e| param_err("plant", e);
    Ok(Some(match p {
        PlantSpec::Mass(p) => Box::new(Mass::from_params(p).map_err(e)?),
        PlantSpec::StickSlipRig(p) => Box::new(StickSlipRig::from_params(p).map_err(e)?),
        PlantSpec::FirstOrderDrive(p) => Box::new(FirstOrderDrive::from_params(p).map_err(e)?),
        PlantSpec::DcMotor(p) => Box::new(DcMotor::from_params(p).map_err(e)?),
        PlantSpec::Kinematic {} => return Ok(None),
    }))
}

fn options(s: &SolverSpec, o: &OutputSpec, t0: f64, span: f64) -> Result<Options, SpecError> {
    let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
    let method = Method::ALL.into_iter().find(|m| m.name() == s.method).ok_or_else(|| {
        SpecError::at(
            "solver.method",
            format!(
                "unknown method `{}`; known: {}{}",
                s.method,
                names.join(", "),
                did_you_mean(&s.method, names.clone())
            ),
        )
    })?;
    let h = s.h.map(|h| positive("solver.h", h)).transpose()?;
    if (!method.is_adaptive() || s.fixed_step) && h.is_none() {
        return Err(SpecError::at(
            "solver.h",
            format!("a fixed step h [s] is required for `{}`", method.name()),
        ));
    }
    if let Some(h) = h {
        if h > span {
            return Err(SpecError::at("solver.h", format!("value {h} exceeds the time span {span}")));
        }
    }
    let sampling = match (o.interval, &o.times) {
        (Some(_), Some(_)) => {
            return Err(SpecError::at("output.times", "give either `interval` or `times`, not both"))
        }
        (None, Some(times)) => Sampling::At(output_times(times, t0, t0 + span)?.into()),
        (Some(dt), None) => {
            let dt = positive("output.interval", dt)?;
            // a typo here (1e-12 for 1e-2) would fill the disk: refuse more than 1e9 rows
            const MAX_ROWS: f64 = 1e9;
            if span / dt > MAX_ROWS {
                return Err(SpecError::at(
                    "output.interval",
                    format!("value {dt} gives {:.3e} rows over {span} s; allowed at most {MAX_ROWS:e} (raise the interval)", span / dt),
                ));
            }
            Sampling::Interval(dt)
        }
        (None, None) => Sampling::EverySteps,
    };
    if let Some(ts) = o.t_start {
        if !(ts.is_finite() && ts >= t0 && ts <= t0 + span) {
            return Err(SpecError::at(
                "output.t_start",
                format!("value {ts} is out of range: allowed [{t0}, {}] (the run's span)", t0 + span),
            ));
        }
    }
    Ok(Options {
        method,
        tol: Tolerance { rtol: positive("solver.rtol", s.rtol)?, atol: positive("solver.atol", s.atol)? },
        h,
        fixed_step: s.fixed_step,
        h_max: s.h_max.map(|h| positive("solver.h_max", h)).transpose()?.unwrap_or(f64::INFINITY),
        max_steps: s.max_steps,
        max_wall_s: s.max_wall_s.map(|w| positive("solver.max_wall_s", w)).transpose()?,
        sampling,
        step_control: match s.step_control {
            crate::scenario::spec::StepControlSpec::Integral => crate::solve::StepControl::Integral,
            crate::scenario::spec::StepControlSpec::Pi => crate::solve::StepControl::Pi,
            crate::scenario::spec::StepControlSpec::Predictive => crate::solve::StepControl::Predictive,
        },
        grid: crate::sim::StepGrid::Adaptive,
    })
}

/// `output.times`: finite, strictly ascending, inside `[t0, t_end]`, at most 10^7.
fn output_times(times: &[f64], t0: f64, t_end: f64) -> Result<Vec<f64>, SpecError> {
    const MAX_TIMES: usize = 10_000_000;
    if times.is_empty() || times.len() > MAX_TIMES {
        return Err(SpecError::at(
            "output.times",
            format!("{} instants given; allowed 1 to {MAX_TIMES}", times.len()),
        ));
    }
    for (k, &t) in times.iter().enumerate() {
        if !(t.is_finite() && t >= t0 && t <= t_end) {
            return Err(SpecError::at(
                "output.times",
                format!("times[{k}] = {t} is out of range: allowed [{t0}, {t_end}] (the run's span)"),
            ));
        }
        if k > 0 && t <= times[k - 1] {
            return Err(SpecError::at(
                "output.times",
                format!(
                    "times[{k}] = {t} does not exceed times[{}] = {}: must ascend strictly",
                    k - 1,
                    times[k - 1]
                ),
            ));
        }
    }
    Ok(times.to_vec())
}

/// `[initial]` keys naming controller/compensator states: each must be one of
/// `names[first..]` (not a mode flag), finite; written into `x0`.
fn initial_states(
    given: &std::collections::BTreeMap<String, f64>,
    names: &[String],
    first: usize,
    x0: &mut [f64],
) -> Result<(), SpecError> {
    let settable: Vec<&str> =
        names.iter().skip(first).map(String::as_str).filter(|n| !n.contains("mode")).collect();
    for (key, &value) in given {
        let path = format!("initial.{key}");
        let Some(i) = names.iter().skip(first).position(|n| n == key && !n.contains("mode")) else {
            let known =
                if settable.is_empty() { "none in this set-up".to_string() } else { settable.join(", ") };
            return Err(SpecError::at(
                path,
                format!(
                    "unknown initial state `{key}`; besides x, v, z: {known}{}",
                    did_you_mean(key, settable.iter().copied())
                ),
            ));
        };
        x0[first + i] = finite(&path, value)?;
    }
    Ok(())
}

/// A plot's panels and settings: no empty panel, `ylim`/`logy` naming a panel's first
/// column, limits finite and ascending (positive on a log axis).
fn check_plot(k: usize, p: &PlotSpec) -> Result<(), SpecError> {
    let at = |key: &str| format!("output.plot[{k}].{key}");
    if p.y.is_empty() || p.y.iter().any(|c| c.columns().is_empty()) {
        return Err(SpecError::at(at("y"), "every panel needs a column: y = [\"x\", [\"v\", \"r\"]]"));
    }
    let firsts: Vec<&str> = p.y.iter().map(|c| c.columns()[0].as_str()).collect();
    let panel = |key: &str, c: &str| {
        if firsts.contains(&c) {
            Ok(())
        } else {
            Err(SpecError::at(
                at(key),
                format!("`{c}` is not the first column of a panel; panels: {}", firsts.join(", ")),
            ))
        }
    };
    for c in &p.logy {
        panel("logy", c)?;
    }
    for (c, [lo, hi]) in &p.ylim {
        panel("ylim", c)?;
        let log = p.logy.contains(c);
        if !(lo.is_finite() && hi.is_finite() && lo < hi && (!log || *lo > 0.0)) {
            return Err(SpecError::at(
                at(&format!("ylim.{c}")),
                format!(
                    "[{lo}, {hi}] is not a range: allowed two finite numbers, the first smaller{}",
                    if log { ", both positive (log axis)" } else { "" }
                ),
            ));
        }
    }
    Ok(())
}

fn check_output(o: &OutputSpec) -> Result<(), SpecError> {
    check_parquet("output.formats", &o.formats)
}

/// Build one run from a parsed spec.
pub fn build(spec: &ScenarioSpec, label: String) -> Result<Scenario, SpecError> {
    let ex = &spec.experiment;
    let t0 = finite("experiment.t0", ex.t0)?;
    let t_end = finite("experiment.t_end", ex.t_end)?;
    if t_end <= t0 {
        return Err(SpecError::at("experiment.t_end", format!("value {t_end} must exceed t0 = {t0}")));
    }
    let f = friction(&spec.friction)?;
    let treat = treatment(&spec.treatment)?;
    let u = signal("input", &spec.input)?;
    let options = options(&spec.solver, &spec.output, t0, t_end - t0)?;
    check_output(&spec.output)?;
    let work = super::sanity::warnings(spec, &options, &u, t_end - t0);
    let init = &spec.initial;
    let z = match &init.z {
        Some(z) if z.len() != f.n_states() => {
            return Err(SpecError::at(
                "initial.z",
                format!(
                    "{} values given; model `{}` has {} internal states",
                    z.len(),
                    f.name(),
                    f.n_states()
                ),
            ))
        }
        Some(z) => z.clone(),
        None => vec![0.0; f.n_states()],
    };
    finite("initial.x", init.x)?;
    finite("initial.v", init.v)?;
    for (i, &zi) in z.iter().enumerate() {
        finite(&format!("initial.z[{i}]"), zi)?;
    }
    let mut warnings: Vec<String> = work;
    warnings.extend(super::sanity::magnitude_warnings("friction", &f.params(), &f.values()));
    let friction_params = f.params().into_iter().zip(f.values()).map(|(s, v)| (s.name, v, s.unit)).collect();
    let friction_name = f.name().to_string();
    let friction = f.clone();
    let (system, x0, velocity_index): (Box<dyn OdeSystem + Send>, Vec<f64>, Option<usize>) =
        match plant(&spec.plant)? {
            None => {
                if spec.controller.is_some() {
                    return Err(SpecError::at(
                        "controller",
                        "a kinematic plant cannot be controlled: its motion is prescribed",
                    ));
                }
                warnings.extend(f.warnings().into_iter().map(|w| w.0));
                initial_states(&init.states, &[], 0, &mut [])?;
                let mut x0 = vec![init.x];
                x0.extend(&z);
                (Box::new(KinematicDrive::new(f, u)), x0, None)
            }
            Some(p) => {
                let vi = p.velocity_index();
                let act = super::control_build::actuation(
                    spec.controller.as_ref(),
                    spec.compensation.as_ref(),
                    &spec.reference,
                    spec.sampling.as_ref(),
                    &spec.actuator,
                    u,
                    f.as_ref(),
                    t0,
                )?;
                let sys = FrictionSystem::with_actuation(p, f, treat, act);
                warnings.extend(sys.warnings().into_iter().map(|w| w.0));
                if let Some(why) = sys.relay_unsupported() {
                    return Err(SpecError::at("controller", format!("{why}; give [sampling] ts")));
                }
                warnings.extend(super::control_build::clamping_warning(spec, sys.actuation()));
                let mut x0 = sys.initial_state(&[init.x, init.v]);
                let np = sys.plant_dim();
                x0[np..np + z.len()].copy_from_slice(&z);
                initial_states(&init.states, &sys.state_names(), np + z.len(), &mut x0)?;
                (Box::new(sys), x0, Some(vi))
            }
        };
    let (states, outputs) = (system.state_names(), system.output_names());
    let columns = crate::sim::column_names(&states, &outputs);
    for (k, p) in spec.output.plot.iter().enumerate() {
        check_plot(k, p)?;
        for c in std::iter::once(&p.x).chain(p.y.iter().flat_map(PanelColumns::columns)) {
            if !columns.contains(&c.as_str()) {
                return Err(SpecError::at(
                    format!("output.plot[{k}]"),
                    format!(
                        "unknown column `{c}`; columns: {}{}",
                        columns.join(", "),
                        did_you_mean(c, columns.iter().copied())
                    ),
                ));
            }
        }
    }
    Ok(Scenario {
        name: ex.name.clone(),
        label,
        description: ex.description.clone(),
        source: ex.source.clone(),
        system,
        x0,
        t0,
        t_end,
        options,
        units: unit_system(&spec.plant),
        velocity_index,
        position_index: 0,
        friction_name,
        friction_params,
        friction,
        warnings,
        output: spec.output.clone(),
        spec: spec.clone(),
    })
}

/// The units a plant's columns are in (rotary plants: rad, rad/s, N·m).
pub fn unit_system(plant: &PlantSpec) -> crate::core::units::UnitSystem {
    match plant {
        PlantSpec::FirstOrderDrive(_) => crate::core::units::UnitSystem::Rotary,
        PlantSpec::DcMotor(_) => crate::core::units::UnitSystem::Motor,
        _ => crate::core::units::UnitSystem::Linear,
    }
}
