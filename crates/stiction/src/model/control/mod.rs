//! Feedback control of the drive: controllers behind one trait, references, and the
//! actuation path (continuous or sampled with ZOH, delay, quantisation, saturation, PWM).
//!
//! Sign convention: the error is `e = r − x` (reference minus measured position) and the
//! controller output `u` is the force/torque (or voltage) applied to the plant.

mod clamping;
mod compensation;
mod disturbance;
mod feedback;
mod filippov;
mod friction_observer;
mod pid;
mod reset;
mod smc;
mod velocity;

/// Position references are signals of time like inputs (`r`, `ṙ`, `r̈` from `eval`).
pub use crate::model::input::Input as Reference;
pub use compensation::{Compensated, Compensator, Feedforward, LuGreObserver};
pub use disturbance::DisturbanceObserver;
pub use feedback::{Actuation, Actuator, Feedback, LoopEval, Sampler};
pub use filippov::{PlantView, Relay, RelayMode};
pub use friction_observer::FrictionObserver;
pub use pid::{AntiWindup, Pid};
pub use reset::{ResetIntegral, ResetRule};
pub use smc::{SlidingMode, Surface};
pub use velocity::PiVelocity;

/// What a controller sees at an instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    /// Time [s].
    pub t: f64,
    /// Measured position [m or rad].
    pub x: f64,
    /// Measured velocity [m/s or rad/s].
    pub v: f64,
    /// Reference position.
    pub r: f64,
    /// Reference velocity.
    pub r_dot: f64,
    /// Reference acceleration.
    pub r_ddot: f64,
    /// Reference jerk (third derivative).
    pub r_jerk: f64,
    /// Acceleration of the plant under the applied force (continuous use; 0 when sampled).
    pub a: f64,
    /// The band `[lo, hi]` this law's output must stay in (continuous use): the actuator
    /// saturation `±U`, shifted by `−F̂` inside a compensation wrapper; `None` when sampled
    /// or unknown.
    pub u_band: Option<(f64, f64)>,
    /// The rate at which both band edges move (`−dF̂/dt` inside a compensation wrapper).
    pub u_band_rate: f64,
}

impl Signals {
    /// Position error `e = r − x`.
    pub fn e(&self) -> f64 {
        self.r - self.x
    }
    /// Error rate `ė = ṙ − v`.
    pub fn e_dot(&self) -> f64 {
        self.r_dot - self.v
    }
}

/// A feedback law `u = k(signals, x_c)` with internal states `x_c` and their dynamics.
///
/// Continuous use integrates `x_c` with the plant; sampled use advances them once per sample
/// period `ts` by the forward-Euler update `x_c ← x_c + ts·ẋ_c` (the textbook digital
/// implementation) and holds `u` between samples.
pub trait Controller: Send + Sync + std::fmt::Debug {
    /// Name, e.g. `"pid"`.
    fn name(&self) -> &'static str;
    /// Number of internal states.
    fn n_states(&self) -> usize {
        0
    }
    /// Names of the internal states.
    fn state_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Unsaturated output `u`. Must not read `s.a`: the plant acceleration follows from
    /// this output, and a continuous loop evaluates the output once per right-hand side
    /// (with `a = 0`) for both the force and [`Self::derivatives`]
    /// ([`Actuation::continuous_loop`](super::control::Actuation::continuous_loop)).
    fn output(&self, s: &Signals, xc: &[f64]) -> f64;
    /// State rates; `u_applied` is the output after actuator limits (for anti-windup).
    fn derivatives(&self, _s: &Signals, _xc: &[f64], _u: f64, _u_applied: f64, _dxc: &mut [f64]) {}
    /// Discrete jump after each sampled update (e.g. an integrator reset); sampled use only.
    fn on_sample(&self, _s: &Signals, _xc: &mut [f64]) {}
    /// Number of guard functions of a hybrid law in continuous use: the simulator locates
    /// their zero crossings as events (to the bracket of round-off) and calls [`Self::on_guard`].
    fn n_guards(&self) -> usize {
        0
    }
    /// Evaluate the guards into `g`; guard `k` fires when it goes from `≥ 0` to `< 0`, and a
    /// guard must be `≥ 0` again after its jump.
    fn guards(&self, _s: &Signals, _xc: &[f64], _g: &mut [f64]) {}
    /// The jump of the states when guard `k` fires (continuous use); returns the event label.
    fn on_guard(&self, _k: usize, _s: &Signals, _xc: &mut [f64]) -> &'static str {
        "controller"
    }
    /// Whether the law keeps its output within `s.u_band` itself, by located modes, so the
    /// actuator must not clamp it again (continuous use).
    fn limits_output(&self, _s: &Signals) -> bool {
        false
    }
    /// A relay law `u ∈ [lo, hi]` switched by `s` (sliding-mode control) describes itself
    /// here, so continuous use runs it exactly in Filippov's sense (see [`Relay`]).
    fn relay(&self, _s: &Signals, _xc: &[f64]) -> Option<Relay> {
        None
    }
    /// Boxed clone.
    fn clone_box(&self) -> Box<dyn Controller>;
}

impl Clone for Box<dyn Controller> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// One-line docs of the feedback laws and compensators offered in experiment files
/// (`[controller] type = …`, `[compensation] type = …`), for `stiction models`.
pub static LISTING: &[(&str, &str)] = &[
    ("pid", "u = Kp e + Ki int e + Kd e' (+ m_ff r''), e = r - x; filter tf, anti_windup none|clamping|back_calculation"),
    ("pi_velocity", "u = Kp (r - v) + Ki int (r - v); the reference is a velocity"),
    ("reset_integral", "PID, z+ = 0 when e crosses zero with z e+ < 0 (Beerens et al. 2019); rule sign_condition|every_crossing"),
    ("relay_smc", "u = -k sgn(eps' + lambda eps), eps = x - r; continuous use slides exactly (Filippov)"),
    ("terminal_smc", "u = -k sgn(eps' + beta |eps|^(q/p) sgn eps), eps = x - r"),
    ("time_optimal_smc", "u = -U sgn(eps + alpha m/U eps'^2 sgn eps') (Ruderman); T = 2 sqrt((alpha+1/2) m |eps0|/U)"),
    ("feedforward", "compensation: u += F_model(r, r') + m r'' with the [friction] model"),
    ("lugre_observer", "compensation: LuGre observer z_hat' = v - sigma0 |v| z_hat/g(v) - k (x - r), u += F_hat (Sec. V)"),
    ("disturbance_observer", "compensation: d_hat = Q(s)(u - m s v), Q = 1/(tau s + 1), u += d_hat"),
    ("friction_observer", "compensation: observer on b Fv' + Fv = D v, Fc' = sigma v (1 - Fc sgn v / C) (lecture)"),
];

/// Human-readable listing of [`LISTING`].
pub fn listing() -> String {
    LISTING.iter().map(|(n, d)| format!("{n:<22} {d}\n")).collect()
}
