//! Feedback sections of an experiment file: `[controller]`, `[compensation]`, `[reference]`,
//! `[sampling]`, `[actuator]`, and their build into `model::control::Actuation`. With a
//! controller, `[input]` becomes a load disturbance added to the actuator force.

use super::error::SpecError;
use super::spec::InputSpec;
use crate::model::control::{
    Actuation, Actuator, AntiWindup, Compensated, Controller, DisturbanceObserver, Feedback, Feedforward,
    FrictionObserver, LuGreObserver, PiVelocity, Pid, ResetIntegral, ResetRule, Sampler, SlidingMode,
    Surface,
};
use crate::model::friction::{FrictionModel, LuGre};
use crate::model::input::Input;
use serde::{Deserialize, Serialize};

/// `[controller]`, tagged by `type`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// PID family (`ki = 0`: P/PD, `kd = 0`: P/PI).
    Pid {
        /// [N/m]
        kp: f64,
        /// [N/(m s)]
        #[serde(default)]
        ki: f64,
        /// [N s/m]
        #[serde(default)]
        kd: f64,
        /// Derivative filter time constant [s] (0: measured velocity).
        #[serde(default)]
        tf: f64,
        /// `none`, `clamping`, `back_calculation`.
        #[serde(default = "none")]
        anti_windup: String,
        /// Back-calculation tracking time [s].
        #[serde(default = "one")]
        tt: f64,
        /// Inertia feedforward m_ff r'' [kg].
        #[serde(default)]
        mass_ff: f64,
    },
    /// PID with the integrator reset at error zero crossings (Beerens et al. 2019).
    ResetIntegral {
        /// [N/m]
        kp: f64,
        /// [N/(m s)], > 0
        ki: f64,
        /// [N s/m]
        #[serde(default)]
        kd: f64,
        /// Derivative filter time constant [s] (0: measured velocity).
        #[serde(default)]
        tf: f64,
        /// `sign_condition` (reset when the integrator would push past the set-point) or
        /// `every_crossing` (Clegg).
        #[serde(default = "sign_condition")]
        rule: String,
    },
    /// PI velocity control (the reference is a velocity).
    PiVelocity {
        /// [N s/m]
        kp: f64,
        /// [N/m]
        ki: f64,
    },
    /// `u = −k sgn(ε̇ + λ ε)`.
    RelaySmc {
        /// [N]
        k: f64,
        /// [1/s]
        lambda: f64,
    },
    /// `u = −k sgn(ε̇ + β |ε|^{q/p} sgn ε)`.
    TerminalSmc {
        /// [N]
        k: f64,
        /// surface gain
        beta: f64,
        /// exponent q/p in (0, 1)
        q_over_p: f64,
    },
    /// `u = −U sgn(ε + α m/U ε̇² sgn ε̇)`.
    TimeOptimalSmc {
        /// `U` [N]
        u_max: f64,
        /// α (> 0.5 sliding, ≤ 0.5 twisting)
        alpha: f64,
        /// the mass the law assumes [kg]
        m: f64,
    },
}

fn none() -> String {
    "none".into()
}
fn one() -> f64 {
    1.0
}
fn sign_condition() -> String {
    "sign_condition".into()
}

/// `[compensation]`: uses the `[friction]` model (a perfect-model compensator).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum CompensationSpec {
    /// No compensation (lets a variant switch it off).
    None,
    /// `u += F̂(ṙ) + m r̈`.
    Feedforward {
        /// Inertia feedforward [kg].
        #[serde(default)]
        mass: f64,
    },
    /// Disturbance observer on the nominal mass, filter `1/(tau s + 1)`.
    DisturbanceObserver {
        /// Nominal mass [kg].
        mass: f64,
        /// Filter time constant [s].
        tau: f64,
    },
    /// Observer on the dynamic-extended friction law (lecture): viscous part with lag, Dahl-type
    /// Coulomb part, estimated from velocity and force.
    FrictionObserver {
        /// Nominal mass [kg].
        mass: f64,
        /// Viscous coefficient D [N*s/m].
        d: f64,
        /// Viscous lag b [s].
        b: f64,
        /// Coulomb level C [N].
        c: f64,
        /// Presliding stiffness sigma [N/m].
        sigma: f64,
        /// Velocity injection gain [1/s].
        l1: f64,
        /// Friction injection gain [N/m].
        l2: f64,
    },
    /// LuGre observer, `k` on the position error (paper: 10).
    LugreObserver {
        /// Observer gain.
        k: f64,
        /// Inertia feedforward [kg].
        #[serde(default)]
        mass: f64,
    },
}

/// `[sampling]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// Sample period [s].
    pub ts: f64,
    /// Computation delay [samples].
    #[serde(default)]
    pub delay: usize,
    /// Encoder resolution [counts per m or rad].
    #[serde(default)]
    pub counts_per_unit: Option<f64>,
}

/// `[actuator]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// `|u| ≤ saturation`.
    #[serde(default)]
    pub saturation: Option<f64>,
    /// PWM duty-cycle levels over ±saturation.
    #[serde(default)]
    pub pwm_levels: Option<u32>,
}

/// Longest computation delay accepted [samples] (the pipeline holds one value per sample).
const MAX_DELAY: usize = 100_000;

fn pos(path: &str, v: f64) -> Result<f64, SpecError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SpecError::at(path, format!("value {v} is out of range: allowed (0, inf)")))
    }
}

fn nonneg(path: &str, v: f64) -> Result<f64, SpecError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(SpecError::at(path, format!("value {v} is out of range: allowed [0, inf)")))
    }
}

fn controller(c: &ControllerSpec) -> Result<Box<dyn Controller>, SpecError> {
    Ok(match c {
        ControllerSpec::Pid { kp, ki, kd, tf, anti_windup, tt, mass_ff } => {
            let aw = match anti_windup.as_str() {
                "none" => AntiWindup::None,
                "clamping" => AntiWindup::Clamping,
                "back_calculation" => AntiWindup::BackCalculation { tt: pos("controller.tt", *tt)? },
                o => {
                    return Err(SpecError::at(
                        "controller.anti_windup",
                        format!("unknown `{o}`; allowed: none, clamping, back_calculation"),
                    ))
                }
            };
            Box::new(Pid {
                kp: nonneg("controller.kp", *kp)?,
                ki: nonneg("controller.ki", *ki)?,
                kd: nonneg("controller.kd", *kd)?,
                tf: nonneg("controller.tf", *tf)?,
                anti_windup: aw,
                mass_ff: nonneg("controller.mass_ff", *mass_ff)?,
            })
        }
        ControllerSpec::ResetIntegral { kp, ki, kd, tf, rule } => {
            let rule = match rule.as_str() {
                "sign_condition" => ResetRule::SignCondition,
                "every_crossing" => ResetRule::EveryCrossing,
                o => {
                    return Err(SpecError::at(
                        "controller.rule",
                        format!("unknown `{o}`; allowed: sign_condition, every_crossing"),
                    ))
                }
            };
            let pid = Pid {
                tf: nonneg("controller.tf", *tf)?,
                ..Pid::pid(
                    nonneg("controller.kp", *kp)?,
                    pos("controller.ki", *ki)?,
                    nonneg("controller.kd", *kd)?,
                )
            };
            Box::new(ResetIntegral { pid, rule })
        }
        ControllerSpec::PiVelocity { kp, ki } => {
            Box::new(PiVelocity { kp: nonneg("controller.kp", *kp)?, ki: nonneg("controller.ki", *ki)? })
        }
        ControllerSpec::RelaySmc { k, lambda } => Box::new(SlidingMode {
            k: pos("controller.k", *k)?,
            surface: Surface::Linear { lambda: nonneg("controller.lambda", *lambda)? },
        }),
        ControllerSpec::TerminalSmc { k, beta, q_over_p } => {
            if !(*q_over_p > 0.0 && *q_over_p < 1.0) {
                return Err(SpecError::at(
                    "controller.q_over_p",
                    format!("value {q_over_p} is out of range: allowed (0, 1)"),
                ));
            }
            Box::new(SlidingMode {
                k: pos("controller.k", *k)?,
                surface: Surface::Terminal { beta: pos("controller.beta", *beta)?, q_over_p: *q_over_p },
            })
        }
        ControllerSpec::TimeOptimalSmc { u_max, alpha, m } => Box::new(SlidingMode {
            k: pos("controller.u_max", *u_max)?,
            surface: Surface::TimeOptimal {
                alpha: pos("controller.alpha", *alpha)?,
                m: pos("controller.m", *m)?,
            },
        }),
    })
}

/// The continuous set-ups whose clamping anti-windup is not solved exactly: under a
/// compensator whose estimate rate cannot be formed (LuGre observer, feedforward through a
/// dynamic model) with a saturating actuator. They run; where the output would slide along
/// the limit the run ends with `event_chatter` instead.
pub fn clamping_warning(spec: &super::spec::ScenarioSpec, act: &Actuation) -> Option<String> {
    let clamping = matches!(&spec.controller, Some(ControllerSpec::Pid { anti_windup, ki, .. }) if anti_windup == "clamping" && *ki > 0.0);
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
pub fn actuation(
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
        Some(CompensationSpec::Feedforward { mass }) => {
            let ff = Feedforward { model: friction.clone_box(), mass: nonneg("compensation.mass", *mass)? };
            law = Box::new(Compensated::new(law, ff));
        }
        Some(CompensationSpec::DisturbanceObserver { mass, tau }) => {
            let dob = DisturbanceObserver {
                mass: pos("compensation.mass", *mass)?,
                tau: pos("compensation.tau", *tau)?,
            };
            law = Box::new(Compensated::new(law, dob));
        }
        Some(CompensationSpec::FrictionObserver { mass, d, b, c, sigma, l1, l2 }) => {
            let obs = FrictionObserver {
                mass: pos("compensation.mass", *mass)?,
                d: nonneg("compensation.d", *d)?,
                b: pos("compensation.b", *b)?,
                c: pos("compensation.c", *c)?,
                sigma: pos("compensation.sigma", *sigma)?,
                l1: nonneg("compensation.l1", *l1)?,
                l2: nonneg("compensation.l2", *l2)?,
            };
            law = Box::new(Compensated::new(law, obs));
        }
        Some(CompensationSpec::LugreObserver { k, mass }) => {
            let model = LuGre::from_values(&friction.values())
                .ok()
                .filter(|_| friction.name() == "lugre")
                .ok_or_else(|| {
                    SpecError::at(
                        "compensation.type",
                        "the LuGre observer needs `model = \"lugre\"` in [friction]",
                    )
                })?;
            let obs = LuGreObserver {
                model,
                k: nonneg("compensation.k", *k)?,
                mass: nonneg("compensation.mass", *mass)?,
            };
            law = Box::new(Compensated::new(law, obs));
        }
    }
    let sampler = sampling
        .map(|s| -> Result<Sampler, SpecError> {
            let counts = s.counts_per_unit.map(|c| pos("sampling.counts_per_unit", c)).transpose()?;
            if s.delay > MAX_DELAY {
                return Err(SpecError::at(
                    "sampling.delay",
                    format!("value {} is out of range: allowed [0, {MAX_DELAY}] samples", s.delay),
                ));
            }
            Ok(Sampler {
                ts: pos("sampling.ts", s.ts)?,
                delay: s.delay,
                counts_per_unit: counts,
                t_first: t0,
            })
        })
        .transpose()?;
    if act.pwm_levels == Some(0) {
        return Err(SpecError::at("actuator.pwm_levels", "value 0 is out of range: allowed [1, 4294967295]"));
    }
    if act.pwm_levels.is_some() && act.saturation.is_none() {
        return Err(SpecError::at("actuator.pwm_levels", "needs `saturation` (the full-scale force)"));
    }
    let actuator = Actuator {
        saturation: act.saturation.map(|s| pos("actuator.saturation", s)).transpose()?,
        pwm_levels: act.pwm_levels,
    };
    let mut fb = Feedback::new(law, super::build::signal("reference", r)?, actuator, sampler);
    fb.disturbance = input;
    Ok(Actuation::Feedback(fb))
}
