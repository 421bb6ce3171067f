//! Karnopp's velocity-band friction (D. Karnopp, ASME J. Dyn. Syst. Meas. Control 107, 1985).
//!
//! Inside `|v| < Δv` the contact counts as stuck: the friction force balances the applied
//! force up to the static level, `F = clamp(f_app, −Fs, Fs)`; outside the band the sliding
//! law `F = Fc sgn(v) + σ2 v` applies. The same band is offered as a *treatment* for any
//! static map (see `model::system::Treatment::Karnopp`); both use [`karnopp_band`].

use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::{require_ge, validate};

/// Friction inside/outside a Karnopp band: `clamp(f_app, −neg, pos)` for `|v| < dv` (the
/// static bounds `[−Fs⁻, Fs⁺]`), else `sliding`.
#[inline]
pub(crate) fn karnopp_band(v: f64, f_app: f64, (neg, pos): (f64, f64), dv: f64, sliding: f64) -> f64 {
    if v.abs() < dv {
        f_app.clamp(-neg, pos)
    } else {
        sliding
    }
}

/// Karnopp model. Parameters: `fc` [N], `fs` [N] (`fs >= fc`), `sigma2` [N·s/m],
/// `dv` [m/s] half-width of the stick band.
#[derive(Debug, Clone, PartialEq)]
pub struct Karnopp {
    /// Kinetic level `Fc` [N].
    pub fc: f64,
    /// Static level `Fs >= Fc` [N].
    pub fs: f64,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
    /// Stick band half-width `Δv` [m/s].
    pub dv: f64,
}

impl Karnopp {
    /// Validated constructor.
    pub fn new(fc: f64, fs: f64, sigma2: f64, dv: f64) -> Result<Self, ParamError> {
        Self::from_values(&[fc, fs, sigma2, dv])
    }
    /// From the flat vector `[fc, fs, sigma2, dv]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("karnopp", &Self::spec(), p)?;
        require_ge("fs", p[1], "fs >= fc", p[0])?;
        Ok(Karnopp { fc: p[0], fs: p[1], sigma2: p[2], dv: p[3] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::non_negative("fc", "N", "kinetic (Coulomb) friction level"),
            ParamSpec::non_negative("fs", "N", "static (break-away) level, fs >= fc"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
            ParamSpec::positive("dv", "m/s", "half-width of the stick velocity band"),
        ]
    }
}

impl Default for Karnopp {
    fn default() -> Self {
        Karnopp { fc: 1.0, fs: 1.5, sigma2: 0.4, dv: 1e-4 }
    }
}

impl FrictionModel for Karnopp {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![crate::core::params::FS_GE_FC]
    }
    fn name(&self) -> &'static str {
        "karnopp"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        karnopp_band(c.v, c.f_app, (self.fs, self.fs), self.dv, self.steady_force(c.v))
    }
    fn steady_force(&self, v: f64) -> f64 {
        self.fc * sgn(v) + self.sigma2 * v
    }
    fn needs_applied_force(&self) -> bool {
        true
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.fc, self.fs, self.sigma2, self.dv]
    }
    super::plumbing!();
}
