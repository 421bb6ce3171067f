//! The feedback sections built into `model::control::Actuation`: the controller, the
//! compensator around it, the sampler, the actuator and the reference (`control_spec.rs`
//! holds their tables).

use super::control_spec::*;
use super::error::{param_err, SpecError};
use super::signal::signal;
use super::spec::{InputSpec, ScenarioSpec};
use crate::core::ParamTable;
use crate::model::control::{
    Actuation, Actuator, AntiWindup, Compensated, Controller, DisturbanceObserver, Feedback, Feedforward,
    FrictionObserver, LuGreObserver, PiVelocity, Pid, ResetIntegral, ResetRule, Sampler, SlidingMode,
    Surface,
};
use crate::model::friction::{FrictionModel, LuGre};
use crate::model::input::Input;

/// A table's check, its errors under `[section]`.
fn checked<T: ParamTable>(section: &str, t: &T) -> Result<(), SpecError> {
    t.check().map_err(|e| param_err(section, e))
}

fn controller(c: &ControllerSpec) -> Result<Box<dyn Controller>, SpecError> {
    let at = "controller";
    Ok(match c {
        ControllerSpec::Pid(p) => {
            checked(at, p)?;
            let anti_windup = match p.anti_windup {
                AntiWindupChoice::None => AntiWindup::None,
                AntiWindupChoice::Clamping => AntiWindup::Clamping,
                AntiWindupChoice::BackCalculation => AntiWindup::BackCalculation { tt: p.tt },
            };
            Box::new(Pid { kp: p.kp, ki: p.ki, kd: p.kd, tf: p.tf, anti_windup, mass_ff: p.mass_ff })
        }
        ControllerSpec::ResetIntegral(p) => {
            checked(at, p)?;
            let rule = match p.rule {
                ResetRuleChoice::SignCondition => ResetRule::SignCondition,
                ResetRuleChoice::EveryCrossing => ResetRule::EveryCrossing,
            };
            Box::new(ResetIntegral { pid: Pid { tf: p.tf, ..Pid::pid(p.kp, p.ki, p.kd) }, rule })
        }
        ControllerSpec::PiVelocity(p) => {
            checked(at, p)?;
            Box::new(PiVelocity { kp: p.kp, ki: p.ki })
        }
        ControllerSpec::RelaySmc(p) => {
            checked(at, p)?;
            Box::new(SlidingMode { k: p.k, surface: Surface::Linear { lambda: p.lambda } })
        }
        ControllerSpec::TerminalSmc(p) => {
            checked(at, p)?;
            Box::new(SlidingMode {
                k: p.k,
                surface: Surface::Terminal { beta: p.beta, q_over_p: p.q_over_p },
            })
        }
        ControllerSpec::TimeOptimalSmc(p) => {
            checked(at, p)?;
            Box::new(SlidingMode { k: p.u_max, surface: Surface::TimeOptimal { alpha: p.alpha, m: p.m } })
        }
    })
}

/// The continuous set-ups whose clamping anti-windup is not solved exactly: under a
/// compensator whose estimate rate cannot be formed (LuGre observer, feedforward through a
/// dynamic model) with a saturating actuator. They run; where the output would slide along
/// the limit the run ends with `event_chatter` instead.
pub(crate) fn clamping_warning(spec: &ScenarioSpec, act: &Actuation) -> Option<String> {
    let clamping = matches!(&spec.controller, Some(ControllerSpec::Pid(p)) if p.anti_windup == AntiWindupChoice::Clamping && p.ki > 0.0);
    let continuous_saturated = spec.sampling.is_none() && spec.actuator.saturation.is_some();
    (clamping && continuous_saturated && !act.law_keeps_limit()).then(|| {
        "continuous clamping anti-windup under this [compensation] with a saturating actuator: the \
         estimate's rate is not known, so the output cannot slide exactly along the limit; where it \
         would, the run ends with event_chatter — use back_calculation, or [sampling] ts"
            .to_string()
    })
}

/// Build the actuation: feedback if `[controller]` is given (then `input` is a disturbance).
#[allow(clippy::too_many_arguments)]
pub(crate) fn actuation(
    ctrl: Option<&ControllerSpec>,
    comp: Option<&CompensationSpec>,
    r: &InputSpec,
    sampling: Option<&SamplingSpec>,
    act: &ActuatorSpec,
    input: Input,
    friction: &dyn FrictionModel,
    t0: f64,
) -> Result<Actuation, SpecError> {
    let Some(c) = ctrl else {
        if comp.is_some() || sampling.is_some() {
            return Err(SpecError::at(
                "controller",
                "missing: [compensation] and [sampling] need a [controller]",
            ));
        }
        return Ok(Actuation::Open(input));
    };
    let mut law = controller(c)?;
    match comp {
        None | Some(CompensationSpec::None) => {}
        Some(CompensationSpec::Feedforward(p)) => {
            checked("compensation", p)?;
            let ff = Feedforward { model: friction.clone_box(), mass: p.mass };
            law = Box::new(Compensated::new(law, ff));
        }
        Some(CompensationSpec::DisturbanceObserver(p)) => {
            checked("compensation", p)?;
            law = Box::new(Compensated::new(law, DisturbanceObserver { mass: p.mass, tau: p.tau }));
        }
        Some(CompensationSpec::FrictionObserver(p)) => {
            checked("compensation", p)?;
            let obs =
                FrictionObserver { mass: p.mass, d: p.d, b: p.b, c: p.c, sigma: p.sigma, l1: p.l1, l2: p.l2 };
            law = Box::new(Compensated::new(law, obs));
        }
        Some(CompensationSpec::LugreObserver(p)) => {
            checked("compensation", p)?;
            let model = LuGre::from_values(&friction.values())
                .ok()
                .filter(|_| friction.name() == "lugre")
                .ok_or_else(|| {
                    SpecError::at(
                        "compensation.type",
                        "the LuGre observer needs `model = \"lugre\"` in [friction]",
                    )
                })?;
            law = Box::new(Compensated::new(law, LuGreObserver { model, k: p.k, mass: p.mass }));
        }
    }
    let sampler = sampling
        .map(|s| -> Result<Sampler, SpecError> {
            checked("sampling", s)?;
            Ok(Sampler { ts: s.ts, delay: s.delay, counts_per_unit: s.counts_per_unit, t_first: t0 })
        })
        .transpose()?;
    checked("actuator", act)?;
    if act.pwm_levels.is_some() && act.saturation.is_none() {
        return Err(SpecError::at("actuator.pwm_levels", "needs `saturation` (the full-scale force)"));
    }
    let actuator = Actuator { saturation: act.saturation, pwm_levels: act.pwm_levels };
    let mut fb = Feedback::new(law, signal("reference", r)?, actuator, sampler);
    fb.disturbance = input;
    Ok(Actuation::Feedback(fb))
}
