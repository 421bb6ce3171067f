//! Describing functions `N(A)` of the friction laws and the classical nonlinearities of a
//! drive, in python-control's convention: for the input `A sin θ` the output's first harmonic
//! is `b1 sin θ + a1 cos θ` and
//!
//! `N(A) = (b1 + j a1) / A`,  `b1 = (1/π) ∫₀^{2π} F(A sin θ) sin θ dθ`,  `a1 = (1/π) ∫ F cos θ dθ`.
//!
//! Closed forms: Coulomb `4 Fc/(π A)`, Coulomb + viscous `4 Fc/(π A) + σ2`, saturation
//! (slope `s`, limit `b`) `(2s/π)(asin(b/A) + (b/A)√(1 − b²/A²))` for `A > b`, the relay with
//! hysteresis (levels `±d`, switching at `±h`) `(4d/(πA))(√(1 − h²/A²) − j h/A)` for `A > h`.
//! Any memoryless law `F(v)` (Stribeck curves, asymmetric levels) numerically by composite
//! Gauss–Legendre quadrature on each half period (where a discontinuity at the zero crossings
//! falls on the panel ends), real because `∮ F(A sin θ) cos θ dθ = 0` for a static map. Dynamic
//! laws (LuGre, Dahl, Maxwell-slip, …) depend on the frequency as well: `N(A, ω)` is measured
//! from the simulated steady response of the contact driven by `v = A sin ωt`
//! ([`dynamic`], through [`super::frf::frequency_response`]).

use super::frf::{frequency_response, FrfPoint, FrfSettings};
use crate::model::friction::FrictionModel;
use crate::model::input::Input;
use crate::model::kinematic::KinematicDrive;
use crate::sim::Options;
use std::f64::consts::PI;

/// A describing-function value `N = re + j im`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gain {
    /// Real part (in phase with the input).
    pub re: f64,
    /// Imaginary part (in quadrature: negative is a lag).
    pub im: f64,
}

impl Gain {
    fn real(re: f64) -> Gain {
        Gain { re, im: 0.0 }
    }
}

/// The LuGre law in gross sliding without damping and Stribeck bump (`σ1 = σ2 = 0`,
/// `Fs = Fc`), in closed form to first order in its presliding transient. After each reversal
/// the bristle deflection follows `dz/ds = 1 − σ0 z/Fc` from `−Fc/σ0` over the distance `s`
/// slid since, so `F = Fc (1 − 2 e^{−σ0 s/Fc})`, and near the reversal `s ≈ A ω t²/2`: the
/// Coulomb square wave less a Gaussian `2Fc e^{−t²/τ²}`, `τ = √(2Fc/(σ0 A ω))`, after each
/// reversal. Its first harmonic (`cos ωt ≈ 1`, `sin ωt ≈ ωt` over the Gaussian) gives
///
/// `N = (4 Fc/(π A)) (1 − (ωτ)²/2) − j 2 Fc ω τ/(√π A)`,
///
/// a lag growing as `√ω` (valid for `ωτ ≪ 1`, next terms `O((ωτ)³)`).
/// Damping `σ1` adds a lead during the bristle flip (`σ1 ż`, `ż ≈ 2v` there), which at high
/// `Aω` outweighs this lag (Table I's `σ1`, A = 1.5 m/s, ω = 1.7 rad/s: `im = +9.7e-4`).
pub fn lugre_undamped_sliding(fc: f64, sigma0: f64, a: f64, omega: f64) -> Gain {
    let tau = (2.0 * fc / (sigma0 * a * omega)).sqrt();
    let wt = omega * tau;
    Gain { re: 4.0 * fc / (PI * a) * (1.0 - 0.5 * wt * wt), im: -2.0 * fc * wt / (PI.sqrt() * a) }
}

/// Coulomb friction `Fc sgn v`: `4 Fc/(π A)`.
pub fn coulomb(fc: f64, a: f64) -> Gain {
    Gain::real(4.0 * fc / (PI * a))
}

/// Coulomb plus viscous friction `Fc sgn v + σ2 v`: `4 Fc/(π A) + σ2`.
pub fn coulomb_viscous(fc: f64, sigma2: f64, a: f64) -> Gain {
    Gain::real(4.0 * fc / (PI * a) + sigma2)
}

/// Saturation of slope `slope` at `±limit`.
pub fn saturation(limit: f64, slope: f64, a: f64) -> Gain {
    if a <= limit {
        return Gain::real(slope);
    }
    let r = limit / a;
    Gain::real(2.0 * slope / PI * (r.asin() + r * (1.0 - r * r).sqrt()))
}

/// Relay with hysteresis: output `±d`, switching up at `+h` and down at `−h`; 0 for `A ≤ h`
/// (the relay never switches, its output has no first harmonic).
pub fn relay_hysteresis(d: f64, h: f64, a: f64) -> Gain {
    if a <= h {
        return Gain::real(0.0);
    }
    let r = h / a;
    let k = 4.0 * d / (PI * a);
    Gain { re: k * (1.0 - r * r).sqrt(), im: -k * r }
}

/// Gauss–Legendre nodes and weights on [−1, 1], 5 points (exact to degree 9).
const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// Panels per half period: kinks inside a panel (a saturation's corner) cost accuracy as
/// `panels⁻²`; 2000 panels give ~1e-8 there and full precision for smooth laws.
const PANELS: usize = 2000;

/// Panels of [`memoryless_rough`]: ~1e-6 at a kink (`panels⁻²`), full precision for smooth laws.
const ROUGH_PANELS: usize = 200;

/// `N(A)` of a memoryless law `f` (any shape, odd or not), by quadrature.
pub fn memoryless(f: impl Fn(f64) -> f64, a: f64) -> Gain {
    quadrature(&f, a, nodes(false))
}

/// [`memoryless`] on a tenth of the panels: for scans that only need the sign of `N(A) − c`
/// away from its zeros, and for figures (10× fewer evaluations of the law).
pub fn memoryless_rough(f: impl Fn(f64) -> f64, a: f64) -> Gain {
    quadrature(&f, a, nodes(true))
}

fn quadrature(f: &impl Fn(f64) -> f64, a: f64, nodes: &[(f64, f64)]) -> Gain {
    let mut b1 = 0.0;
    for &(c, s) in nodes {
        b1 += c * f(a * s) * s;
    }
    Gain::real(b1 / (PI * a))
}

/// The quadrature of [`memoryless`] over `θ ∈ [0, 2π]` (`PANELS` Gauss–Legendre panels per
/// half period): per node its weight `h w/2` and `sin θ`, computed once — they do not depend
/// on the law or the amplitude, and the `sin` of 20 000 nodes per `N(A)` was 83 % of a
/// hunting analysis that solves for the cycle's amplitude (`pid_coulomb_df_cycle`).
/// `rough`: [`ROUGH_PANELS`] panels, else [`PANELS`].
fn nodes(rough: bool) -> &'static [(f64, f64)] {
    static NODES: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    static ROUGH: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    let (cell, panels) = if rough { (&ROUGH, ROUGH_PANELS) } else { (&NODES, PANELS) };
    cell.get_or_init(|| {
        let h = PI / panels as f64;
        let mut v = Vec::with_capacity(2 * panels * GL5.len());
        for half in [0.0, PI] {
            for p in 0..panels {
                let mid = half + (p as f64 + 0.5) * h;
                for (x, w) in GL5 {
                    let th = mid + 0.5 * h * x;
                    v.push((0.5 * h * w, th.sin()));
                }
            }
        }
        v
    })
}

/// `N(A)` of a friction law's steady curve `F_ss(v)` (the static describing function; for a
/// dynamic law it is the limit of [`dynamic`] at low frequency and large amplitude).
pub fn steady(model: &dyn FrictionModel, a: f64) -> Gain {
    memoryless(|v| model.steady_force(v), a)
}

/// [`steady`] by [`memoryless_rough`].
pub fn steady_rough(model: &dyn FrictionModel, a: f64) -> Gain {
    memoryless_rough(|v| model.steady_force(v), a)
}

/// `N(A, ω)` of a friction law, from the steady response of the contact driven by the velocity
/// `A sin ωt` at each `omega` (first harmonic over `settings.measure` periods after the
/// transient; the points carry the simulation's status). `gain`·`e^{j phase}` is `N`.
pub fn dynamic(
    model: &dyn FrictionModel,
    a: f64,
    omegas: &[f64],
    settings: &FrfSettings,
    opts: &Options,
) -> Vec<FrfPoint> {
    let n = 1 + model.n_states();
    let s = FrfSettings { amplitude: a, ..settings.clone() };
    // the measured column: the `friction` output, after the states and the `v` output
    frequency_response(omegas, &s, opts, n + 1, |omega| {
        let v = Input::Sine { offset: 0.0, amplitude: a, omega, phase: 0.0 };
        Some((KinematicDrive::new(model.clone_box(), v), vec![0.0; n]))
    })
}

/// `N` of a point of [`dynamic`].
pub fn gain_of(p: &FrfPoint) -> Gain {
    Gain { re: p.gain * p.phase.cos(), im: p.gain * p.phase.sin() }
}
