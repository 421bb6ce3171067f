//! Elasto-plastic friction (P. Dupont, V. Hayward, B. Armstrong, F. Altpeter, "Single state
//! elastoplastic friction models", IEEE TAC 47(5), 2002):
//!
//! `dz/dt = v (1 − α(z, v) z / z_ss(v))`, `z_ss(v) = sgn(v) g(v)/σ0`,
//! `g(v) = Fc + (Fs − Fc) exp(−(v/vs)^2)`, `F = σ0 z + σ1 dz/dt + σ2 v`, with
//!
//! `α = 0` for `|z| ≤ z_ba` or `sgn z ≠ sgn v`; `α = 1` for `|z| ≥ |z_ss|`;
//! `α = ½ sin(π (|z| − (|z_ss| + z_ba)/2) / (|z_ss| − z_ba)) + ½` in between.
//!
//! Below the break-away displacement `z_ba` the contact is purely elastic: no drift under
//! small oscillating forces, where LuGre drifts.

use super::shapes::{stribeck_gauss, stribeck_gauss_and_slope};
use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::validate;

/// Elasto-plastic model. Parameters: `sigma0` [N/m], `sigma1` [N·s/m], `sigma2` [N·s/m],
/// `fc` [N], `fs` [N] (`fs >= fc`), `vs` [m/s], `z_ba` [m] break-away displacement
/// (`0 <= z_ba < fc/sigma0`).
#[derive(Debug, Clone, PartialEq)]
pub struct ElastoPlastic {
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
    /// Break-away displacement `z_ba` [m], below which motion is purely elastic.
    pub z_ba: f64,
}

impl ElastoPlastic {
    /// From the flat vector `[sigma0, sigma1, sigma2, fc, fs, vs, z_ba]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("elasto_plastic", &Self::spec(), p)?;
        crate::core::params::require_ge("fs", p[4], "fs >= fc", p[3])?;
        let zmax = p[3] / p[0];
        if p[6] >= zmax {
            return Err(ParamError::Relation {
                name: "z_ba".into(),
                value: p[6],
                relation: "z_ba < fc/sigma0".into(),
                bound: zmax,
            });
        }
        Ok(ElastoPlastic {
            sigma0: p[0],
            sigma1: p[1],
            sigma2: p[2],
            fc: p[3],
            fs: p[4],
            vs: p[5],
            z_ba: p[6],
        })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::positive("sigma0", "N/m", "bristle stiffness"),
            ParamSpec::non_negative("sigma1", "N*s/m", "bristle (micro) damping"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
            ParamSpec::positive("fc", "N", "Coulomb friction level"),
            ParamSpec::positive("fs", "N", "static friction level, fs >= fc"),
            ParamSpec::positive("vs", "m/s", "Stribeck velocity"),
            ParamSpec::non_negative("z_ba", "m", "break-away displacement, z_ba < fc/sigma0"),
        ]
    }
    /// Blend `α(z, v)` ∈ [0, 1].
    pub fn alpha(&self, z: f64, v: f64) -> f64 {
        if sgn(z) != sgn(v) || sgn(v) == 0.0 {
            return 0.0;
        }
        let zss = stribeck_gauss(self.fc, self.fs, self.vs, v) / self.sigma0;
        let a = z.abs();
        if a <= self.z_ba {
            0.0
        } else if a >= zss {
            1.0
        } else {
            let arg = std::f64::consts::PI * (a - 0.5 * (zss + self.z_ba)) / (zss - self.z_ba);
            0.5 * arg.sin() + 0.5
        }
    }
    fn zdot(&self, v: f64, z: f64) -> f64 {
        if v == 0.0 {
            return 0.0;
        }
        let zss = sgn(v) * stribeck_gauss(self.fc, self.fs, self.vs, v) / self.sigma0;
        v * (1.0 - self.alpha(z, v) * z / zss)
    }
}

impl Default for ElastoPlastic {
    /// Table I of the LuGre paper with `z_ba = 0.5 Fc/σ0`.
    fn default() -> Self {
        ElastoPlastic {
            sigma0: 1e5,
            sigma1: 1e5_f64.sqrt(),
            sigma2: 0.4,
            fc: 1.0,
            fs: 1.5,
            vs: 1e-3,
            z_ba: 5e-6,
        }
    }
}

impl FrictionModel for ElastoPlastic {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![
            crate::core::params::FS_GE_FC,
            crate::core::params::Relation {
                target: "z_ba",
                scale: &[("fc", 1.0), ("sigma0", -1.0)],
                lo: 0.0,
                hi: 1.0 - 1e-9,
                text: "z_ba < fc/sigma0",
            },
        ]
    }
    fn name(&self) -> &'static str {
        "elasto_plastic"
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
        self.sigma0 * z[0] + self.sigma1 * self.zdot(c.v, z[0]) + self.sigma2 * c.v
    }
    fn derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) {
        dz[0] = self.zdot(c.v, z[0]);
    }
    fn partials(&self, c: &Contact, z: &[f64], p: &mut [f64]) -> bool {
        // ż = v − α(z, v) |v| σ0 z / g(v) (v ≠ 0); in the transition band
        // α = ½ sin(θ) + ½, θ = π (|z| − (Z + z_ba)/2)/(Z − z_ba), Z = g/σ0:
        // ∂θ/∂|z| = π/(Z − z_ba), ∂θ/∂Z = π (z_ba − |z|)/(Z − z_ba)².
        let (v, z) = (c.v, z[0]);
        let (zd_v, zd_z) = if v == 0.0 {
            (1.0, 0.0)
        } else {
            let (g, dg) = stribeck_gauss_and_slope(self.fc, self.fs, self.vs, v);
            let alpha = self.alpha(z, v);
            let big_z = g / self.sigma0;
            let (a, b) = (z.abs(), self.z_ba);
            let band = sgn(z) == sgn(v) && a > b && a < big_z;
            let (da_z, da_v) = if band {
                let d = big_z - b;
                let theta = std::f64::consts::PI * (a - 0.5 * (big_z + b)) / d;
                let k = 0.5 * theta.cos() * std::f64::consts::PI;
                (k / d * sgn(z), k * (b - a) / (d * d) * dg / self.sigma0)
            } else {
                (0.0, 0.0)
            };
            let w = self.sigma0 * z / g;
            let zd_z = -v.abs() * self.sigma0 / g * (alpha + z * da_z);
            let zd_v = 1.0 - w * (da_v * v.abs() + alpha * (sgn(v) - v.abs() * dg / g));
            (zd_v, zd_z)
        };
        p[..6].copy_from_slice(&[
            0.0,
            self.sigma1 * zd_v + self.sigma2,
            self.sigma0 + self.sigma1 * zd_z,
            0.0,
            zd_v,
            zd_z,
        ]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        sgn(v) * stribeck_gauss(self.fc, self.fs, self.vs, v) + self.sigma2 * v
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.sigma0, self.sigma1, self.sigma2, self.fc, self.fs, self.vs, self.z_ba]
    }
    super::plumbing!();
}
