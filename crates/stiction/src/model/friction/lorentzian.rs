//! Lorentzian Stribeck shape: `F(v) = sgn(v) [Fc + (Fs − Fc) / (1 + (v/vs)^2)] + σ2 v`
//! (Hess & Soom 1990; Armstrong-Hélouvry et al., Automatica 30(7), 1994).

use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::{require_ge, validate};

/// Lorentzian Stribeck map. Parameters: `fc` [N], `fs` [N] (`fs >= fc`), `vs` [m/s],
/// `sigma2` [N·s/m].
#[derive(Debug, Clone, PartialEq)]
pub struct Lorentzian {
    /// Kinetic level `Fc` [N].
    pub fc: f64,
    /// Static level `Fs >= Fc` [N].
    pub fs: f64,
    /// Stribeck velocity `vs` [m/s].
    pub vs: f64,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
}

impl Lorentzian {
    /// Validated constructor.
    pub fn new(fc: f64, fs: f64, vs: f64, sigma2: f64) -> Result<Self, ParamError> {
        Self::from_values(&[fc, fs, vs, sigma2])
    }
    /// From the flat vector `[fc, fs, vs, sigma2]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("lorentzian", &Self::spec(), p)?;
        require_ge("fs", p[1], "fs >= fc", p[0])?;
        Ok(Lorentzian { fc: p[0], fs: p[1], vs: p[2], sigma2: p[3] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::non_negative("fc", "N", "kinetic (Coulomb) friction level"),
            ParamSpec::non_negative("fs", "N", "static (break-away) level, fs >= fc"),
            ParamSpec::positive("vs", "m/s", "Stribeck velocity"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
        ]
    }
}

impl Default for Lorentzian {
    fn default() -> Self {
        Lorentzian { fc: 1.0, fs: 1.5, vs: 0.001, sigma2: 0.4 }
    }
}

impl FrictionModel for Lorentzian {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![crate::core::params::FS_GE_FC]
    }
    fn name(&self) -> &'static str {
        "lorentzian"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        self.steady_force(c.v)
    }
    fn partials(&self, c: &Contact, _z: &[f64], p: &mut [f64]) -> bool {
        // d/dv [sgn v (Fc + (Fs − Fc)/(1 + r²))] = −2 (Fs − Fc) |r| / (vs (1 + r²)²), r = v/vs
        let r = c.v / self.vs;
        let q = 1.0 + r * r;
        p[..2]
            .copy_from_slice(&[0.0, -2.0 * (self.fs - self.fc) * r.abs() / (self.vs * q * q) + self.sigma2]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        let r = v / self.vs;
        sgn(v) * (self.fc + (self.fs - self.fc) / (1.0 + r * r)) + self.sigma2 * v
    }
    fn static_limit(&self) -> Option<f64> {
        Some(self.fs)
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.fc, self.fs, self.vs, self.sigma2]
    }
    super::plumbing!();
}
