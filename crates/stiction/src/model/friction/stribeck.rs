//! Stribeck friction: `F(v) = sgn(v) [Fc + (Fs − Fc) exp(−(|v|/vs)^δ)] + σ2 v`.
//!
//! `δ = 2` is the Gaussian shape of the LuGre paper (Canudas de Wit et al. 1995, eq. (3)),
//! `δ = 1` Tustin's exponential; the lecture writes `Fs e^{−(|v|/S)^α} + Fc + σ|v|`.
//! Set-valued at rest with break-away level `Fs`.

use super::shapes::stribeck;
use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::{require_ge, validate};

/// Stribeck map with exponent `delta`. Parameters: `fc` [N], `fs` [N] (`fs >= fc`),
/// `vs` [m/s] Stribeck velocity, `delta` [-] shape exponent, `sigma2` [N·s/m].
#[derive(Debug, Clone, PartialEq)]
pub struct Stribeck {
    /// Kinetic level `Fc` [N].
    pub fc: f64,
    /// Static level `Fs >= Fc` [N].
    pub fs: f64,
    /// Stribeck velocity `vs` [m/s].
    pub vs: f64,
    /// Shape exponent `δ` [-] (2 Gaussian, 1 Tustin).
    pub delta: f64,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
}

impl Stribeck {
    /// Validated constructor.
    pub fn new(fc: f64, fs: f64, vs: f64, delta: f64, sigma2: f64) -> Result<Self, ParamError> {
        Self::from_values(&[fc, fs, vs, delta, sigma2])
    }
    /// Gaussian shape `δ = 2` (LuGre paper).
    pub fn gaussian(fc: f64, fs: f64, vs: f64, sigma2: f64) -> Result<Self, ParamError> {
        Self::new(fc, fs, vs, 2.0, sigma2)
    }
    /// Tustin's exponential shape `δ = 1`.
    pub fn tustin(fc: f64, fs: f64, vs: f64, sigma2: f64) -> Result<Self, ParamError> {
        Self::new(fc, fs, vs, 1.0, sigma2)
    }
    /// From the flat vector `[fc, fs, vs, delta, sigma2]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("stribeck", &Self::spec(), p)?;
        require_ge("fs", p[1], "fs >= fc", p[0])?;
        Ok(Stribeck { fc: p[0], fs: p[1], vs: p[2], delta: p[3], sigma2: p[4] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::non_negative("fc", "N", "kinetic (Coulomb) friction level"),
            ParamSpec::non_negative("fs", "N", "static (break-away) level, fs >= fc"),
            ParamSpec::positive("vs", "m/s", "Stribeck velocity"),
            ParamSpec::positive("delta", "-", "shape exponent (2 Gaussian, 1 Tustin)"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
        ]
    }
}

impl Default for Stribeck {
    /// LuGre paper Table I levels: `Fc = 1`, `Fs = 1.5`, `vs = 0.001`, `δ = 2`, `σ2 = 0.4`.
    fn default() -> Self {
        Stribeck { fc: 1.0, fs: 1.5, vs: 0.001, delta: 2.0, sigma2: 0.4 }
    }
}

impl FrictionModel for Stribeck {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![crate::core::params::FS_GE_FC]
    }
    fn name(&self) -> &'static str {
        "stribeck"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        self.steady_force(c.v)
    }
    fn partials(&self, c: &Contact, _z: &[f64], p: &mut [f64]) -> bool {
        // d/dv [sgn v (Fc + (Fs − Fc) e^{−(|v|/vs)^δ})] = −(Fs − Fc) e^{−ρ} δ ρ / |v|, ρ = (|v|/vs)^δ
        let a = c.v.abs();
        let rho = (a / self.vs).powf(self.delta);
        let d = if a > 0.0 {
            -(self.fs - self.fc) * super::shapes::exp_neg(rho) * self.delta * rho / a
        } else {
            0.0
        };
        p[..2].copy_from_slice(&[0.0, d + self.sigma2]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        sgn(v) * stribeck(self.fc, self.fs, self.vs, self.delta, v) + self.sigma2 * v
    }
    fn static_limit(&self) -> Option<f64> {
        Some(self.fs)
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.fc, self.fs, self.vs, self.delta, self.sigma2]
    }
    super::plumbing!();
}
