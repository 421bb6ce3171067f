//! Asymmetric Coulomb friction (the dissertation's Fig. 4.1, seeds/001): different kinetic
//! levels for positive and negative sliding, and different static levels,
//!
//! `F = Fc⁺` for `v > 0`, `F = −Fc⁻` for `v < 0`, `F ∈ [−Fs⁻, Fs⁺]` at rest,
//!
//! with `Fs⁺ ≥ Fc⁺`, `Fs⁻ ≥ Fc⁻`. Direction-dependent friction is what a drive with a
//! preloaded spring, a gravity load on an inclined axis or a one-sided seal shows; the stick
//! /slip machine takes its static bounds as they are (`FrictionModel::static_bounds`).

use super::{Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::{require_ge, validate};

/// Asymmetric Coulomb friction with stiction. Parameters `fc_pos`, `fc_neg` [N] (kinetic
/// magnitudes for `v > 0` and `v < 0`), `fs_pos`, `fs_neg` [N] (static magnitudes against a
/// push forwards and backwards).
#[derive(Debug, Clone, PartialEq)]
pub struct CoulombAsymmetric {
    /// Kinetic level for `v > 0`, `Fc⁺` [N].
    pub fc_pos: f64,
    /// Kinetic level for `v < 0`, `Fc⁻` [N] (the force is `−Fc⁻`).
    pub fc_neg: f64,
    /// Static level against a forward push, `Fs⁺ ≥ Fc⁺` [N].
    pub fs_pos: f64,
    /// Static level against a backward push, `Fs⁻ ≥ Fc⁻` [N].
    pub fs_neg: f64,
}

impl CoulombAsymmetric {
    /// From the flat vector `[fc_pos, fc_neg, fs_pos, fs_neg]`.
    pub fn from_values(p: &[f64]) -> Result<Self, ParamError> {
        validate("coulomb_asymmetric", &Self::spec(), p)?;
        require_ge("fs_pos", p[2], "fs_pos >= fc_pos", p[0])?;
        require_ge("fs_neg", p[3], "fs_neg >= fc_neg", p[1])?;
        Ok(CoulombAsymmetric { fc_pos: p[0], fc_neg: p[1], fs_pos: p[2], fs_neg: p[3] })
    }
    /// Parameter specifications.
    pub fn spec() -> Vec<ParamSpec> {
        vec![
            ParamSpec::non_negative("fc_pos", "N", "kinetic friction level for v > 0"),
            ParamSpec::non_negative("fc_neg", "N", "kinetic friction level for v < 0 (force -fc_neg)"),
            ParamSpec::non_negative("fs_pos", "N", "static level against a forward push, fs_pos >= fc_pos"),
            ParamSpec::non_negative("fs_neg", "N", "static level against a backward push, fs_neg >= fc_neg"),
        ]
    }
}

impl Default for CoulombAsymmetric {
    fn default() -> Self {
        CoulombAsymmetric { fc_pos: 1.0, fc_neg: 0.6, fs_pos: 1.2, fs_neg: 0.8 }
    }
}

impl FrictionModel for CoulombAsymmetric {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![
            crate::core::params::Relation {
                target: "fs_pos",
                scale: &[("fc_pos", 1.0)],
                lo: 1.0,
                hi: f64::INFINITY,
                text: "fs_pos >= fc_pos",
            },
            crate::core::params::Relation {
                target: "fs_neg",
                scale: &[("fc_neg", 1.0)],
                lo: 1.0,
                hi: f64::INFINITY,
                text: "fs_neg >= fc_neg",
            },
        ]
    }
    fn name(&self) -> &'static str {
        "coulomb_asymmetric"
    }
    fn force(&self, c: &Contact, _z: &[f64]) -> f64 {
        self.steady_force(c.v)
    }
    fn partials(&self, _c: &Contact, _z: &[f64], p: &mut [f64]) -> bool {
        p[..2].copy_from_slice(&[0.0, 0.0]);
        true
    }
    fn steady_force(&self, v: f64) -> f64 {
        if v > 0.0 {
            self.fc_pos
        } else if v < 0.0 {
            -self.fc_neg
        } else {
            0.0
        }
    }
    fn static_limit(&self) -> Option<f64> {
        Some(self.fs_pos.max(self.fs_neg))
    }
    fn static_bounds(&self) -> Option<(f64, f64)> {
        Some((self.fs_neg, self.fs_pos))
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec()
    }
    fn values(&self) -> Vec<f64> {
        vec![self.fc_pos, self.fc_neg, self.fs_pos, self.fs_neg]
    }
    super::plumbing!();
}
