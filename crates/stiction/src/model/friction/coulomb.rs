//! Coulomb friction with a static level: `F = Fc sgn(v)` for `v ≠ 0`, `F ∈ [−Fs, Fs]` at rest.
//!
//! Reference: C. A. Coulomb (1785); set-valued form as in the lecture (seeds/000, Part I):
//! `F = μ F_N v/|v|` for `v ≠ 0`, `F ∈ [−Fs, Fs]`, `Fs ≥ μ F_N` at `v = 0`.

use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::{require_ge, validate};

/// Coulomb friction with stiction. Parameters: `fc` [N] kinetic level, `fs` [N] static
/// (break-away) level, `fs >= fc`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coulomb {
    /// Kinetic (Coulomb) level `Fc` [N].
    pub fc: f64,
    /// Static (break-away) level `Fs >= Fc` [N].
    pub fs: f64,
}

impl Coulomb {
    /// Validated constructor.
    pub fn new(fc: f64, fs: f64) -> Result<Self, ParamError> {
        Self::from_values(&[fc, fs])
    }
    /// From the flat vector `[fc, fs]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("coulomb", &Self::spec(), p)?;
        require_ge("fs", p[1], "fs >= fc", p[0])?;
        Ok(Coulomb { fc: p[0], fs: p[1] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::non_negative("fc", "N", "kinetic (Coulomb) friction level"),
            ParamSpec::non_negative("fs", "N", "static (break-away) friction level, fs >= fc"),
        ]
    }
}

impl Default for Coulomb {
    fn default() -> Self {
        Coulomb { fc: 1.0, fs: 1.5 }
    }
}

impl FrictionModel for Coulomb {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![crate::core::params::FS_GE_FC]
    }
    fn name(&self) -> &'static str {
        "coulomb"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        self.steady_force(c.v)
    }
    fn partials(&self, _c: &Contact, _z: &[f64], p: &mut [f64]) -> bool {
        p[..2].copy_from_slice(&[0.0, 0.0]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        self.fc * sgn(v)
    }
    fn static_limit(&self) -> Option<f64> {
        Some(self.fs)
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.fc, self.fs]
    }
    super::plumbing!();
}
