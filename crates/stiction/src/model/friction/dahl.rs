//! Dahl's model (P. Dahl, "Solid friction damping of spacecraft oscillations", AIAA 1975):
//!
//! `dF/dx = σ |1 − (F/Fc) sgn v|^i sgn(1 − (F/Fc) sgn v)`, i.e.
//! `dF/dt = σ v |1 − (F/Fc) sgn v|^i sgn(1 − (F/Fc) sgn v)`.
//!
//! For `i = 1`: `dF/dt = σ v − σ |v| F / Fc`; LuGre reduces to it for `σ1 = σ2 = 0`,
//! `Fs = Fc`. The internal state is the friction force itself.

use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::validate;

/// Dahl model. Parameters: `sigma` [N/m] rest stiffness, `fc` [N] Coulomb level,
/// `i` [-] shape exponent.
#[derive(Debug, Clone, PartialEq)]
pub struct Dahl {
    /// Rest stiffness `σ` [N/m].
    pub sigma: f64,
    /// Coulomb level `Fc` [N].
    pub fc: f64,
    /// Shape exponent `i` [-].
    pub i: f64,
}

impl Dahl {
    /// Validated constructor.
    pub fn new(sigma: f64, fc: f64, i: f64) -> Result<Self, ParamError> {
        Self::from_values(&[sigma, fc, i])
    }
    /// From the flat vector `[sigma, fc, i]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("dahl", &Self::spec(), p)?;
        Ok(Dahl { sigma: p[0], fc: p[1], i: p[2] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::positive("sigma", "N/m", "rest stiffness"),
            ParamSpec::positive("fc", "N", "Coulomb friction level"),
            ParamSpec::positive("i", "-", "shape exponent (1 = classical Dahl)"),
        ]
    }
}

impl Default for Dahl {
    fn default() -> Self {
        Dahl { sigma: 1e5, fc: 1.0, i: 1.0 }
    }
}

impl FrictionModel for Dahl {
    fn name(&self) -> &'static str {
        "dahl"
    }
    fn n_states(&self) -> usize {
        1
    }
    fn state_names(&self) -> Vec<String> {
        vec!["dahl_force".into()]
    }
    fn force(&self, _c: &Contact, z: &[f64]) -> f64 {
        z[0]
    }
    fn derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) {
        let r = 1.0 - z[0] / self.fc * sgn(c.v);
        dz[0] = self.sigma * c.v * r.abs().powf(self.i) * sgn(r);
    }
    fn partials(&self, c: &Contact, z: &[f64], p: &mut [f64]) -> bool {
        // ż = σ v |r|^i sgn r, r = 1 − (z/Fc) sgn v; F = z. d(|r|^i sgn r)/dr = i |r|^(i−1)
        let r = 1.0 - z[0] / self.fc * sgn(c.v);
        let zd_v = self.sigma * r.abs().powf(self.i) * sgn(r);
        let zd_z = self.sigma * c.v * self.i * r.abs().powf(self.i - 1.0) * (-sgn(c.v) / self.fc);
        p[..6].copy_from_slice(&[0.0, 0.0, 1.0, 0.0, zd_v, if c.v == 0.0 { 0.0 } else { zd_z }]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        self.fc * sgn(v)
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.sigma, self.fc, self.i]
    }
    super::plumbing!();
}
