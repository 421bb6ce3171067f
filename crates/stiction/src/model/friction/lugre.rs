//! The LuGre model (C. Canudas de Wit, H. Olsson, K. J. Åström, P. Lischinsky, "A new model
//! for control of systems with friction", IEEE TAC 40(3), 1995, eqs. (1)-(3)):
//!
//! `dz/dt = v − σ0 |v| z / g(v)`, `g(v) = Fc + (Fs − Fc) exp(−(v/vs)^2)` [N],
//! `F = σ0 z + σ1(v) dz/dt + σ2 v`.
//!
//! (The paper writes `σ0 g(v)` for the Stribeck curve; here `g` is in newtons.) Optional
//! velocity-dependent micro-damping `σ1(v) = σ1 exp(−(v/vd)^2)` (Canudas de Wit's later
//! remedy for the passivity loss of a constant `σ1`); `vd = 0` means constant `σ1`.
//!
//! Properties: `|z(0)| ≤ Fs/σ0 ⇒ |z(t)| ≤ Fs/σ0`; with constant `σ1` the map `v → F` is
//! passive only where `σ1 ≤ 4 g(v)/|v|` (reported by [`FrictionModel::warnings`]).

use super::shapes::{stribeck_gauss, stribeck_gauss_and_slope};
use super::{Contact, FrictionModel, ParamError, ParamSpec, ParamWarning};
use crate::core::params::validate;

/// LuGre model. Parameters: `sigma0` [N/m] bristle stiffness, `sigma1` [N·s/m]
/// micro-damping, `sigma2` [N·s/m] viscous, `fc` [N], `fs` [N] (usually `fs >= fc`: the
/// Stribeck dip; `fs < fc` is allowed with a warning — `g(v)` then rises from `fs` to `fc`,
/// still positive, and an identification may pass through such points), `vs` [m/s],
/// `vd` [m/s] (0 = constant `sigma1`).
#[derive(Debug, Clone, PartialEq)]
pub struct LuGre {
    /// Bristle stiffness `σ0` [N/m].
    pub sigma0: f64,
    /// Bristle damping `σ1` [N·s/m].
    pub sigma1: f64,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
    /// Coulomb level `Fc` [N].
    pub fc: f64,
    /// Static level `Fs >= Fc` [N].
    pub fs: f64,
    /// Stribeck velocity `vs` [m/s].
    pub vs: f64,
    /// Damping roll-off velocity `vd` [m/s]; 0 keeps `σ1` constant.
    pub vd: f64,
}

impl LuGre {
    /// The parameter set of Table I of the paper (used in all its examples, unit mass):
    /// `σ0 = 1e5`, `σ1 = √1e5`, `σ2 = 0.4`, `Fc = 1`, `Fs = 1.5`, `vs = 0.001`.
    pub fn table1() -> Self {
        LuGre { sigma0: 1e5, sigma1: 1e5_f64.sqrt(), sigma2: 0.4, fc: 1.0, fs: 1.5, vs: 1e-3, vd: 0.0 }
    }
    /// From the flat vector `[sigma0, sigma1, sigma2, fc, fs, vs, vd]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("lugre", &Self::spec(), p)?;
        Ok(LuGre { sigma0: p[0], sigma1: p[1], sigma2: p[2], fc: p[3], fs: p[4], vs: p[5], vd: p[6] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::positive("sigma0", "N/m", "bristle stiffness"),
            ParamSpec::non_negative("sigma1", "N*s/m", "bristle (micro) damping"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
            ParamSpec::positive("fc", "N", "Coulomb friction level"),
            ParamSpec::positive("fs", "N", "static friction level (fs < fc warns)"),
            ParamSpec::positive("vs", "m/s", "Stribeck velocity"),
            ParamSpec::non_negative("vd", "m/s", "sigma1 roll-off velocity (0 = constant sigma1)"),
        ]
    }
    /// Stribeck curve `g(v)` [N].
    #[inline]
    pub fn g(&self, v: f64) -> f64 {
        stribeck_gauss(self.fc, self.fs, self.vs, v)
    }
    /// Micro-damping `σ1(v)` [N·s/m].
    #[inline]
    pub fn sigma1_at(&self, v: f64) -> f64 {
        if self.vd > 0.0 {
            let r = v / self.vd;
            self.sigma1 * super::shapes::exp_neg(r * r)
        } else {
            self.sigma1
        }
    }
    /// Bristle rate `dz/dt = v − σ0 |v| z / g(v)` [m/s].
    #[inline]
    pub fn zdot(&self, v: f64, z: f64) -> f64 {
        self.zdot_at(v, z, self.g(v))
    }
    /// [`LuGre::zdot`] with `g(v)` known.
    #[inline]
    fn zdot_at(&self, v: f64, z: f64, g: f64) -> f64 {
        v - self.sigma0 * v.abs() * z / g
    }
    /// Does the passivity condition `σ1(v) |v| ≤ 4 g(v)` hold at `v`?
    pub fn passive_at(&self, v: f64) -> bool {
        self.sigma1_at(v) * v.abs() <= 4.0 * self.g(v)
    }
    /// Velocity ranges `[lo, hi)` (|v|, m/s) where passivity fails, located on a log grid
    /// from `1e-6 vs` to `1e8 vs` and refined by bisection; `hi = inf` if it never recovers.
    pub fn passivity_violations(&self) -> Vec<(f64, f64)> {
        let (lo, hi, n) = ((self.vs * 1e-6).ln(), (self.vs * 1e8).ln(), 1400);
        let at = |k: usize| (lo + (hi - lo) * k as f64 / n as f64).exp();
        let refine = |mut a: f64, mut b: f64| {
            // passive_at(a) != passive_at(b); bisect to the boundary.
            let pa = self.passive_at(a);
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                if self.passive_at(m) == pa {
                    a = m
                } else {
                    b = m
                }
            }
            0.5 * (a + b)
        };
        let mut out = Vec::new();
        let mut start: Option<f64> = if self.passive_at(at(0)) { None } else { Some(0.0) };
        for k in 1..=n {
            let (p0, p1) = (self.passive_at(at(k - 1)), self.passive_at(at(k)));
            if p0 && !p1 {
                start = Some(refine(at(k - 1), at(k)));
            } else if !p0 && p1 {
                out.push((start.take().unwrap_or(0.0), refine(at(k - 1), at(k))));
            }
        }
        if let Some(s) = start {
            out.push((s, f64::INFINITY));
        }
        out
    }
}

impl Default for LuGre {
    fn default() -> Self {
        Self::table1()
    }
}

impl FrictionModel for LuGre {
    fn name(&self) -> &'static str {
        "lugre"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn state_names(&self) -> Vec<String> {
        vec!["z".into()]
    }
    fn stored_energy(&self, z: &[f64]) -> Option<f64> {
        Some(0.5 * self.sigma0 * z[0] * z[0])
    }
    fn force(&self, c: &Contact, z: &[f64]) -> f64 {
        self.sigma0 * z[0] + self.sigma1_at(c.v) * self.zdot(c.v, z[0]) + self.sigma2 * c.v
    }
    fn derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) {
        dz[0] = self.zdot(c.v, z[0]);
    }
    fn force_and_derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) -> f64 {
        let zd = self.zdot(c.v, z[0]);
        dz[0] = zd;
        self.sigma0 * z[0] + self.sigma1_at(c.v) * zd + self.sigma2 * c.v
    }
    fn partials(&self, c: &Contact, z: &[f64], p: &mut [f64]) -> bool {
        // ż = v − σ0 |v| z / g,  F = σ0 z + σ1(v) ż + σ2 v; layout [F; ż] × [x, v, z]
        let (v, z) = (c.v, z[0]);
        let (g, dg) = stribeck_gauss_and_slope(self.fc, self.fs, self.vs, v);
        let zd = self.zdot_at(v, z, g);
        let zd_z = -self.sigma0 * v.abs() / g;
        let zd_v = 1.0 - self.sigma0 * z * (super::sgn(v) * g - v.abs() * dg) / (g * g);
        let s1 = self.sigma1_at(v);
        let ds1 = if self.vd > 0.0 { s1 * (-2.0 * v / (self.vd * self.vd)) } else { 0.0 };
        p[..6].copy_from_slice(&[
            0.0,
            ds1 * zd + s1 * zd_v + self.sigma2,
            self.sigma0 + s1 * zd_z,
            0.0,
            zd_v,
            zd_z,
        ]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        super::sgn(v) * self.g(v) + self.sigma2 * v
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.sigma0, self.sigma1, self.sigma2, self.fc, self.fs, self.vs, self.vd]
    }
    fn warnings(&self) -> Vec<ParamWarning> {
        let rising = (self.fs < self.fc).then(|| {
            ParamWarning(format!(
                "lugre: fs = {} < fc = {}: the steady curve rises with speed (no Stribeck dip)",
                self.fs, self.fc
            ))
        });
        rising
            .into_iter()
            .chain(self.passivity_violations().into_iter().map(|(lo, hi)| {
                let range = if hi.is_finite() {
                    format!("{} <= |v| < {} m/s", fmt_g(lo), fmt_g(hi))
                } else {
                    format!("|v| >= {} m/s", fmt_g(lo))
                };
                ParamWarning(format!(
                    "lugre: with sigma1 = {} N*s/m the map v -> F is not passive for {range} (passivity \
                     needs sigma1(v) |v| <= 4 g(v), paper Sec. II). This is so for the paper's own Table I \
                     set-up and does not make a run wrong; vd > 0 (sigma1(v) = sigma1 exp(-(v/vd)^2)) \
                     makes the model passive",
                    fmt_g(self.sigma1)
                ))
            }))
            .collect()
    }
    super::plumbing!();
}

/// A number for a message: four decimals, or four digits in scientific notation when small or large.
fn fmt_g(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
        format!("{x:.3e}")
    } else {
        format!("{}", (x * 1e4).round() / 1e4)
    }
}
