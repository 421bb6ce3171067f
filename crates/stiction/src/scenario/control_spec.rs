//! Feedback sections of an experiment file: `[controller]`, `[compensation]`, `[sampling]`,
//! `[actuator]` — their tables (`[reference]` is a signal section, `spec::InputSpec`). With a
//! controller, `[input]` becomes a load disturbance added to the actuator force. Their build
//! into `model::control::Actuation` is `control_build.rs`.

use crate::core::REQUIRED;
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
