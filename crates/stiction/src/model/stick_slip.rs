//! Stick/slip for set-valued friction, written once: the mode machine (slip forwards, stuck,
//! slip backwards) in the spirit of Modelica's `PartialFriction`, and the closed set of
//! alternative treatments (tanh regularisation, Karnopp band, naive sign).
//!
//! Exact switching (the default):
//! * **stuck** — the contact velocity is held at 0 and the friction force is whatever the
//!   force balance needs, `F = f_app`; guard `min(Fs⁺ − f_app, f_app + Fs⁻)` (`Fs − |f_app|`
//!   for a symmetric law): break-away when the other forces leave the static bounds
//!   `[−Fs⁻, Fs⁺]`, into slip in the direction of `f_app`;
//! * **slip d** (d = ±1) — `F = F_ss(v)` evaluated on the side `d` (so `F(0) = d·F_ss(0⁺)`);
//!   guard `d·v`: at `v = 0` (located exactly) the velocity is snapped to 0 and the contact
//!   sticks if `f_app` is within the static bounds, reverses if it pushes the other way
//!   beyond them, or grazes on.

use super::friction::karnopp::karnopp_band;
use super::friction::{sgn, FrictionModel};

/// How a set-valued law is treated at `v = 0` (a closed choice, not a model property).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Treatment {
    /// Exact stick/slip mode machine with located events (default).
    Exact,
    /// `F = tanh(v/eps)·|F_ss(|v|)|`: smooth, no true stick. `eps` [m/s].
    Tanh {
        /// Velocity scale [m/s].
        eps: f64,
    },
    /// Karnopp band of half-width `dv` [m/s] around `v = 0`.
    Karnopp {
        /// Band half-width [m/s].
        dv: f64,
    },
    /// The plain map with `sgn(0) = 0`: what a naive fixed-step simulation integrates.
    Sign,
}

impl Treatment {
    /// Name used in files.
    pub fn name(&self) -> &'static str {
        match self {
            Treatment::Exact => "exact",
            Treatment::Tanh { .. } => "tanh",
            Treatment::Karnopp { .. } => "karnopp",
            Treatment::Sign => "sign",
        }
    }
}

/// Discrete mode of the contact under exact switching.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Sliding with `v > 0`.
    SlipForward,
    /// At rest, friction from the force balance.
    Stuck,
    /// Sliding with `v < 0`.
    SlipBackward,
}

impl Mode {
    /// Direction `d` of the mode (+1, 0, −1).
    pub fn direction(self) -> f64 {
        match self {
            Mode::SlipForward => 1.0,
            Mode::Stuck => 0.0,
            Mode::SlipBackward => -1.0,
        }
    }
    /// Slip mode for a direction sign (`0` gives `Stuck`).
    pub fn slipping(d: f64) -> Mode {
        if d > 0.0 {
            Mode::SlipForward
        } else if d < 0.0 {
            Mode::SlipBackward
        } else {
            Mode::Stuck
        }
    }
    /// Mode for a start state with velocity `v`.
    pub fn from_velocity(v: f64) -> Mode {
        Mode::slipping(sgn(v))
    }
}

/// Sliding force on side `d` of `v = 0`: `F_ss(v)` if `v` has sign `d`, else `F_ss(d·0⁺)`.
#[inline]
pub fn slip_force(map: &dyn FrictionModel, v: f64, d: f64) -> f64 {
    if v * d > 0.0 {
        map.steady_force(v)
    } else {
        map.steady_force(d * f64::MIN_POSITIVE)
    }
}

/// Friction force of a set-valued map under a treatment. `mode` is used by `Exact` only;
/// `fs` are the map's static bounds `(Fs⁻, Fs⁺)` (`F ∈ [−Fs⁻, Fs⁺]` at rest), `f_app` the
/// applied force at the contact.
#[inline]
pub fn treated_force(
    map: &dyn FrictionModel,
    t: Treatment,
    mode: Mode,
    v: f64,
    f_app: f64,
    fs: (f64, f64),
) -> f64 {
    match t {
        Treatment::Exact => match mode {
            Mode::Stuck => f_app,
            m => slip_force(map, v, m.direction()),
        },
        Treatment::Tanh { eps } => (v / eps).tanh() * map.steady_force(v.abs().max(f64::MIN_POSITIVE)).abs(),
        Treatment::Karnopp { dv } => karnopp_band(v, f_app, fs, dv, map.steady_force(v)),
        Treatment::Sign => map.steady_force(v),
    }
}

/// Guard of the current mode: `min(Fs⁺ − f_app, f_app + Fs⁻)` when stuck (for a symmetric
/// law exactly `Fs − |f_app|`), `d·v` when slipping.
#[inline]
pub fn guard(mode: Mode, v: f64, f_app: f64, (neg, pos): (f64, f64)) -> f64 {
    match mode {
        Mode::Stuck => (pos - f_app).min(f_app + neg),
        m => m.direction() * v,
    }
}

/// The transition when the guard of `mode` fires, with its event label. `f_app` is the
/// applied force at the instant (with the velocity already snapped to 0 for slip modes).
pub fn transition(mode: Mode, f_app: f64, (neg, pos): (f64, f64)) -> (Mode, &'static str) {
    match mode {
        Mode::Stuck => (Mode::slipping(sgn(f_app)), "slip"),
        m => {
            if -neg <= f_app && f_app <= pos {
                (Mode::Stuck, "stick")
            } else if sgn(f_app) != m.direction() {
                (Mode::slipping(sgn(f_app)), "reversal")
            } else {
                (m, "graze")
            }
        }
    }
}
