//! Viscous friction `F = σ2 v` (the `σ` of the lecture, `σ2` of the LuGre paper).

use super::{Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::validate;

/// Linear viscous friction. Parameter: `sigma2` [N·s/m].
#[derive(Debug, Clone, PartialEq)]
pub struct Viscous {
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
}

impl Viscous {
    /// Validated constructor.
    pub fn new(sigma2: f64) -> Result<Self, ParamError> {
        Self::from_values(&[sigma2])
    }
    /// From the flat vector `[sigma2]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("viscous", &Self::spec(), p)?;
        Ok(Viscous { sigma2: p[0] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient")]
    }
}

impl Default for Viscous {
    fn default() -> Self {
        Viscous { sigma2: 0.4 }
    }
}

impl FrictionModel for Viscous {
    fn name(&self) -> &'static str {
        "viscous"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        self.steady_force(c.v)
    }
    fn partials(&self, _c: &Contact, _z: &[f64], p: &mut [f64]) -> bool {
        p[..2].copy_from_slice(&[0.0, self.sigma2]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        self.sigma2 * v
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.sigma2]
    }
    super::plumbing!();
}
