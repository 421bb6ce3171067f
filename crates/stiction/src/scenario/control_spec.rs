//! Feedback sections of an experiment file: `[controller]`, `[compensation]`, `[reference]`,
//! `[sampling]`, `[actuator]`, and their build into `model::control::Actuation`. With a
//! controller, `[input]` becomes a load disturbance added to the actuator force.

use super::error::SpecError;
use super::spec::InputSpec;
use crate::core::{ParamTable, REQUIRED};
use crate::model::control::{
    Actuation, Actuator, AntiWindup, Compensated, Controller, DisturbanceObserver, Feedback, Feedforward,
    FrictionObserver, LuGreObserver, PiVelocity, Pid, ResetIntegral, ResetRule, Sampler, SlidingMode,
    Surface,
};
use crate::model::friction::{FrictionModel, LuGre};
use crate::model::input::Input;
use serde::{Deserialize, Serialize};

crate::param_table! {
    /// `type = "pid"`: `u = Kp e + Ki ∫e + Kd ė_f (+ m_ff r̈)` (`ki = 0`: P/PD, `kd = 0`: P/PI).
    pub struct PidParams ("pid") {
        kp: f64 = REQUIRED; NonNegative, "N/m", "proportional gain";
        ki: f64 = 0.0; NonNegative, "N/(m*s)", "integral gain";
        kd: f64 = 0.0; NonNegative, "N*s/m", "derivative gain";
        tf: f64 = 0.0; NonNegative, "s", "derivative filter time constant (0: measured velocity)";
        tt: f64 = 1.0; Positive, "s", "back-calculation tracking time";
        mass_ff: f64 = 0.0; NonNegative, "kg", "inertia feedforward m_ff r''";
    }
    choices {
        /// Anti-windup: `none`, `clamping`, `back_calculation`.
        anti_windup: AntiWindupChoice = AntiWindupChoice::None;
    }
}

/// `anti_windup` of `[controller] type = "pid"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AntiWindupChoice {
    /// No protection.
    #[default]
    None,
    /// Conditional integration (exact sliding along the limit in continuous use).
    Clamping,
    /// Back-calculation with tracking time `tt`.
    BackCalculation,
}

crate::param_table! {
    /// `type = "reset_integral"`: PID with the integrator reset at error zero crossings
    /// (Beerens et al. 2019).
    pub struct ResetIntegralParams ("reset_integral") {
        kp: f64 = REQUIRED; NonNegative, "N/m", "proportional gain";
        ki: f64 = REQUIRED; Positive, "N/(m*s)", "integral gain";
        kd: f64 = 0.0; NonNegative, "N*s/m", "derivative gain";
        tf: f64 = 0.0; NonNegative, "s", "derivative filter time constant (0: measured velocity)";
    }
    choices {
        /// Reset rule: `sign_condition` (when the integrator would push past the set-point) or
        /// `every_crossing` (Clegg).
        rule: ResetRuleChoice = ResetRuleChoice::SignCondition;
    }
}

/// `rule` of `[controller] type = "reset_integral"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ResetRuleChoice {
    /// Reset where the integrator would push past the set-point.
    #[default]
    SignCondition,
    /// Reset at every error zero crossing (Clegg integrator).
    EveryCrossing,
}

crate::param_table! {
    /// `type = "pi_velocity"`: PI control of the velocity (the reference is a velocity).
    pub struct PiVelocityParams ("pi_velocity") {
        kp: f64 = REQUIRED; NonNegative, "N*s/m", "proportional gain";
        ki: f64 = REQUIRED; NonNegative, "N/m", "integral gain";
    }
}

crate::param_table! {
    /// `type = "relay_smc"`: `u = −k sgn(ε̇ + λ ε)`.
    pub struct RelaySmcParams ("relay_smc") {
        k: f64 = REQUIRED; Positive, "N", "relay amplitude";
        lambda: f64 = REQUIRED; NonNegative, "1/s", "surface slope";
    }
}

crate::param_table! {
    /// `type = "terminal_smc"`: `u = −k sgn(ε̇ + β |ε|^{q/p} sgn ε)`.
    pub struct TerminalSmcParams ("terminal_smc") {
        k: f64 = REQUIRED; Positive, "N", "relay amplitude";
        beta: f64 = REQUIRED; Positive, "-", "surface gain";
        q_over_p: f64 = REQUIRED; Open(0.0, 1.0), "-", "exponent q/p (finite-time)";
    }
}

crate::param_table! {
    /// `type = "time_optimal_smc"`: `u = −U sgn(ε + α m/U ε̇² sgn ε̇)`.
    pub struct TimeOptimalSmcParams ("time_optimal_smc") {
        u_max: f64 = REQUIRED; Positive, "N", "relay amplitude U";
        alpha: f64 = REQUIRED; Positive, "-", "surface factor (> 1/2 sliding, <= 1/2 twisting)";
        m: f64 = REQUIRED; Positive, "kg", "the mass the law assumes";
    }
}

/// `[controller]`, tagged by `type`; each type's keys are its parameter table.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// PID family.
    Pid(PidParams),
    /// PID with the integrator reset at error zero crossings.
    ResetIntegral(ResetIntegralParams),
    /// PI velocity control.
    PiVelocity(PiVelocityParams),
    /// Relay sliding mode on a linear surface.
    RelaySmc(RelaySmcParams),
    /// Terminal sliding mode.
    TerminalSmc(TerminalSmcParams),
    /// Time-optimal terminal sliding mode (lecture, Part III).
    TimeOptimalSmc(TimeOptimalSmcParams),
}

crate::param_table! {
    /// `type = "feedforward"`: `u += F̂(ṙ) + m r̈` with the `[friction]` model.
    pub struct FeedforwardParams ("feedforward") {
        mass: f64 = 0.0; NonNegative, "kg", "inertia feedforward";
    }
}

crate::param_table! {
    /// `type = "disturbance_observer"`: on the nominal mass, filter `1/(tau s + 1)`.
    pub struct DisturbanceObserverParams ("disturbance_observer") {
        mass: f64 = REQUIRED; Positive, "kg", "nominal mass";
        tau: f64 = REQUIRED; Positive, "s", "filter time constant";
    }
}

crate::param_table! {
    /// `type = "friction_observer"`: observer on the lecture's dynamic-extended friction law
    /// (viscous part with lag, Dahl-type Coulomb part), from velocity and force.
    pub struct FrictionObserverParams ("friction_observer") {
        mass: f64 = REQUIRED; Positive, "kg", "nominal mass";
        d: f64 = REQUIRED; NonNegative, "N*s/m", "viscous coefficient D";
        b: f64 = REQUIRED; Positive, "s", "viscous lag b";
        c: f64 = REQUIRED; Positive, "N", "Coulomb level C";
        sigma: f64 = REQUIRED; Positive, "N/m", "presliding stiffness";
        l1: f64 = REQUIRED; NonNegative, "1/s", "velocity injection gain";
        l2: f64 = REQUIRED; NonNegative, "N/m", "friction injection gain";
    }
}

crate::param_table! {
    /// `type = "lugre_observer"`: LuGre observer with gain `k` on the position error (paper:
    /// 10); needs `model = "lugre"`.
    pub struct LugreObserverParams ("lugre_observer") {
        k: f64 = REQUIRED; NonNegative, "-", "observer gain";
        mass: f64 = 0.0; NonNegative, "kg", "inertia feedforward";
    }
}

/// `[compensation]`: uses the `[friction]` model (a perfect-model compensator).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum CompensationSpec {
    /// No compensation (lets a variant switch it off).
    None,
    /// Model feedforward.
    Feedforward(FeedforwardParams),
    /// Disturbance observer.
    DisturbanceObserver(DisturbanceObserverParams),
    /// Friction observer on the dynamic-extended law.
    FrictionObserver(FrictionObserverParams),
    /// LuGre observer.
    LugreObserver(LugreObserverParams),
}

crate::param_table! {
    /// `[sampling]`: a digital controller.
    pub struct SamplingSpec ("sampling") {
        ts: f64 = REQUIRED; Positive, "s", "sample period";
        delay: usize = 0; Count(0, 100_000), "samples", "computation delay";
        counts_per_unit: Option<f64> = None; Positive, "1/m", "encoder resolution (counts per m or rad)";
    }
}

crate::param_table! {
    /// `[actuator]`: limits of the actuator.
    pub struct ActuatorSpec ("actuator") {
        saturation: Option<f64> = None; Positive, "u", "|u| <= saturation";
        pwm_levels: Option<u32> = None; Count(1, 4_294_967_295), "levels", "PWM duty-cycle levels over +-saturation";
    }
}

/// A table's check, its errors under `[section]`.
fn checked<T: ParamTable>(section: &str, t: &T) -> Result<(), SpecError> {
    t.check().map_err(|e| super::build::param_err(section, e))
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
pub(crate) fn clamping_warning(spec: &super::spec::ScenarioSpec, act: &Actuation) -> Option<String> {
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
    let mut fb = Feedback::new(law, super::build::signal("reference", r)?, actuator, sampler);
    fb.disturbance = input;
    Ok(Actuation::Feedback(fb))
}
