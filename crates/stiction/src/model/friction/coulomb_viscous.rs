//! Coulomb + viscous friction, the basic drive model of the lecture (seeds/000, Part II):
//! `F = Fc sgn(v) + σ2 v` for `v ≠ 0`, `F ∈ [−Fs, Fs]` at rest.

use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::{require_ge, validate};

/// Coulomb + viscous friction with stiction. Parameters: `fc` [N], `fs` [N] (`fs >= fc`),
/// `sigma2` [N·s/m].
#[derive(Debug, Clone, PartialEq)]
pub struct CoulombViscous {
    /// Kinetic level `Fc` [N].
    pub fc: f64,
    /// Static level `Fs >= Fc` [N].
    pub fs: f64,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
}

impl CoulombViscous {
    /// Validated constructor.
    pub fn new(fc: f64, fs: f64, sigma2: f64) -> Result<Self, ParamError> {
        Self::from_values(&[fc, fs, sigma2])
    }
    /// From the flat vector `[fc, fs, sigma2]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("coulomb_viscous", &Self::spec(), p)?;
        require_ge("fs", p[1], "fs >= fc", p[0])?;
        Ok(CoulombViscous { fc: p[0], fs: p[1], sigma2: p[2] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::non_negative("fc", "N", "kinetic (Coulomb) friction level"),
            ParamSpec::non_negative("fs", "N", "static (break-away) level, fs >= fc"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
        ]
    }
}

impl Default for CoulombViscous {
    fn default() -> Self {
        CoulombViscous { fc: 1.0, fs: 1.0, sigma2: 0.4 }
    }
}

impl FrictionModel for CoulombViscous {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![crate::core::params::FS_GE_FC]
    }
    fn name(&self) -> &'static str {
        "coulomb_viscous"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        self.steady_force(c.v)
    }
    fn partials(&self, _c: &Contact, _z: &[f64], p: &mut [f64]) -> bool {
        p[..2].copy_from_slice(&[0.0, self.sigma2]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        self.fc * sgn(v) + self.sigma2 * v
    }
    fn static_limit(&self) -> Option<f64> {
        Some(self.fs)
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.fc, self.fs, self.sigma2]
    }
    super::plumbing!();
}
