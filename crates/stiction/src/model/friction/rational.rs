//! Rational Stribeck shape: `F(v) = sgn(v) [a1 + a2 / (1 + (|v|/vs)^α)] + σ2 v`.
//!
//! A velocity-weakening curve used in drive identification (e.g. Armstrong-Hélouvry's
//! survey of friction models); break-away level `a1 + a2`, kinetic level `a1`.

use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::validate;

/// Rational Stribeck map. Parameters: `a1` [N] kinetic level, `a2` [N] static excess,
/// `vs` [m/s], `alpha` [-], `sigma2` [N·s/m].
#[derive(Debug, Clone, PartialEq)]
pub struct Rational {
    /// Kinetic level `a1` [N].
    pub a1: f64,
    /// Static excess `a2` [N]; break-away level is `a1 + a2`.
    pub a2: f64,
    /// Characteristic velocity `vs` [m/s].
    pub vs: f64,
    /// Shape exponent `α` [-].
    pub alpha: f64,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
}

impl Rational {
    /// Validated constructor.
    pub fn new(a1: f64, a2: f64, vs: f64, alpha: f64, sigma2: f64) -> Result<Self, ParamError> {
        Self::from_values(&[a1, a2, vs, alpha, sigma2])
    }
    /// From the flat vector `[a1, a2, vs, alpha, sigma2]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("rational", &Self::spec(), p)?;
        Ok(Rational { a1: p[0], a2: p[1], vs: p[2], alpha: p[3], sigma2: p[4] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::non_negative("a1", "N", "kinetic friction level"),
            ParamSpec::non_negative("a2", "N", "static excess; break-away level a1 + a2"),
            ParamSpec::positive("vs", "m/s", "characteristic (Stribeck) velocity"),
            ParamSpec::positive("alpha", "-", "shape exponent"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
        ]
    }
}

impl Default for Rational {
    fn default() -> Self {
        Rational { a1: 1.0, a2: 0.5, vs: 0.001, alpha: 2.0, sigma2: 0.4 }
    }
}

impl FrictionModel for Rational {
    fn name(&self) -> &'static str {
        "rational"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        self.steady_force(c.v)
    }
    fn partials(&self, c: &Contact, _z: &[f64], p: &mut [f64]) -> bool {
        // d/dv [sgn v (a1 + a2/(1 + ρ))] = −a2 α ρ / (|v| (1 + ρ)²), ρ = (|v|/vs)^α
        let a = c.v.abs();
        let rho = (a / self.vs).powf(self.alpha);
        let d = if a > 0.0 { -self.a2 * self.alpha * rho / (a * (1.0 + rho) * (1.0 + rho)) } else { 0.0 };
        p[..2].copy_from_slice(&[0.0, d + self.sigma2]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        let m = self.a1 + self.a2 / (1.0 + (v.abs() / self.vs).powf(self.alpha));
        sgn(v) * m + self.sigma2 * v
    }
    fn static_limit(&self) -> Option<f64> {
        Some(self.a1 + self.a2)
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.a1, self.a2, self.vs, self.alpha, self.sigma2]
    }
    super::plumbing!();
}
