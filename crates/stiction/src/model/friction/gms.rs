//! Generalized Maxwell-slip friction (F. Al-Bender, V. Lampaert, J. Swevers, "The generalized
//! Maxwell-slip model: a novel model for friction simulation and compensation", IEEE TAC
//! 50(11), 2005):
//!
//! `F = Σ (k_i z_i + b_i dz_i/dt) + σ2 v`; element force `F_i = k_i z_i`;
//! stuck: `dz_i/dt = v` until `|F_i|` reaches `ν_i s(v)`;
//! slipping: `dF_i/dt = sgn(v) C (1 − F_i / (ν_i s(v)))` until the velocity reverses;
//! `s(v) = Fc + (Fs − Fc) exp(−(|v|/vs)^δ)`, `Σ ν_i = 1`.
//!
//! `C` [N/s] is the attraction rate of a slipping element's force towards its share of the
//! Stribeck curve; `C → ∞` gives rate-independent Maxwell-slip with `w_i = ν_i s(v)`.

use super::shapes::stribeck;
use super::slip_elements as el;
use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::{require_ge, validate};

/// GMS with `N` elements. Flat parameters
/// `[k_1..k_N, b_1..b_N, nu_1..nu_N, fc, fs, vs, delta, c, sigma2]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Gms {
    /// Element stiffnesses `k_i` [N/m].
    pub k: Vec<f64>,
    /// Element dampings `b_i` [N·s/m].
    pub b: Vec<f64>,
    /// Element weights `ν_i` [-], summing to 1.
    pub nu: Vec<f64>,
    /// Coulomb level `Fc` [N].
    pub fc: f64,
    /// Static level `Fs >= Fc` [N].
    pub fs: f64,
    /// Stribeck velocity `vs` [m/s].
    pub vs: f64,
    /// Stribeck exponent `δ` [-].
    pub delta: f64,
    /// Attraction rate `C` [N/s].
    pub c: f64,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
}

/// Tolerance on `Σ ν_i = 1`.
pub const NU_SUM_TOL: f64 = 1e-9;

impl Gms {
    /// From the flat vector for `n` elements.
    pub fn from_values(n: usize, p: &[f64]) -> Result<Self, ParamError> {
        if n == 0 {
            return Err(ParamError::OutOfRange {
                name: "elements".into(),
                value: 0.0,
                allowed: "[1, inf)".into(),
                unit: "-",
            });
        }
        validate("gms", &Self::spec(n), p)?;
        let nu = p[2 * n..3 * n].to_vec();
        let sum: f64 = nu.iter().sum();
        if (sum - 1.0).abs() > NU_SUM_TOL {
            return Err(ParamError::Relation {
                name: "sum(nu)".into(),
                value: sum,
                relation: format!("nu_1 + ... + nu_{n} = 1 (within {NU_SUM_TOL:e})"),
                bound: 1.0,
            });
        }
        let r = &p[3 * n..];
        require_ge("fs", r[1], "fs >= fc", r[0])?;
        Ok(Gms {
            k: p[..n].to_vec(),
            b: p[n..2 * n].to_vec(),
            nu,
            fc: r[0],
            fs: r[1],
            vs: r[2],
            delta: r[3],
            c: r[4],
            sigma2: r[5],
        })
    }
    /// Parameter specifications for `n` elements.
    pub fn spec(n: usize) -> Vec<ParamSpec> {
        let mut s: Vec<ParamSpec> =
            (1..=n).map(|i| ParamSpec::positive(&format!("k{i}"), "N/m", "element stiffness")).collect();
        s.extend((1..=n).map(|i| ParamSpec::non_negative(&format!("b{i}"), "N*s/m", "element damping")));
        s.extend((1..=n).map(|i| {
            ParamSpec::range(&format!("nu{i}"), "-", 0.0, true, 1.0, "element weight, weights sum to 1")
        }));
        s.extend([
            ParamSpec::positive("fc", "N", "Coulomb friction level"),
            ParamSpec::positive("fs", "N", "static friction level, fs >= fc"),
            ParamSpec::positive("vs", "m/s", "Stribeck velocity"),
            ParamSpec::positive("delta", "-", "Stribeck shape exponent"),
            ParamSpec::positive("c", "N/s", "attraction rate of slipping elements"),
            ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"),
        ]);
        s
    }
    /// Number of elements.
    pub fn n(&self) -> usize {
        self.k.len()
    }
    /// Stribeck curve `s(v)` [N].
    pub fn s(&self, v: f64) -> f64 {
        stribeck(self.fc, self.fs, self.vs, self.delta, v)
    }
    fn slip_rate(&self, i: usize, zi: f64, d: f64, v: f64) -> f64 {
        d * self.c / self.k[i] * (1.0 - self.k[i] * zi * d / (self.nu[i] * self.s(v)))
    }
}

impl Default for Gms {
    fn default() -> Self {
        Gms {
            k: vec![2e5, 1e5, 5e4, 2.5e4],
            b: vec![0.0; 4],
            nu: vec![0.1, 0.2, 0.3, 0.4],
            fc: 1.0,
            fs: 1.5,
            vs: 1e-3,
            delta: 2.0,
            c: 100.0,
            sigma2: 0.4,
        }
    }
}

impl FrictionModel for Gms {
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        vec![crate::core::params::FS_GE_FC]
    }
    fn name(&self) -> &'static str {
        "gms"
    }
    fn n_states(&self) -> usize {
        2 * self.n()
    }
    fn state_names(&self) -> Vec<String> {
        el::names("gms", self.n())
    }
    fn stored_energy(&self, z: &[f64]) -> Option<f64> {
        Some(el::stored_energy(self.n(), &self.k, z))
    }
    fn force(&self, c: &Contact, z: &[f64]) -> f64 {
        let mut dz = vec![0.0; 2 * self.n()];
        self.force_and_derivatives(c, z, &mut dz)
    }
    /// The hot path: element rates computed once, used for the damping term too, and no
    /// allocation (the simulator passes the rate slice).
    fn force_and_derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) -> f64 {
        let n = self.n();
        self.derivatives(c, z, dz);
        let damping: f64 = (0..n).map(|i| self.b[i] * dz[i]).sum();
        el::spring_force(n, &self.k, z) + damping + self.sigma2 * c.v
    }
    fn derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) {
        el::derivatives(self.n(), c.v, z, dz, |i, zi, d| self.slip_rate(i, zi, d, c.v));
    }
    fn steady_force(&self, v: f64) -> f64 {
        sgn(v) * self.s(v) + self.sigma2 * v
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec(self.n())
    }
    fn values(&self) -> Vec<f64> {
        let mut p = self.k.clone();
        p.extend(&self.b);
        p.extend(&self.nu);
        p.extend([self.fc, self.fs, self.vs, self.delta, self.c, self.sigma2]);
        p
    }
    fn with_values(&self, values: &[f64]) -> Result<Box<dyn FrictionModel>, ParamError> {
        Ok(Box::new(Self::from_values(self.n(), values)?))
    }
    fn n_switches(&self) -> usize {
        self.n()
    }
    fn switches(&self, c: &Contact, z: &[f64], g: &mut [f64]) {
        let s = self.s(c.v);
        el::switches(self.n(), &self.k, c.v, z, g, |i| self.nu[i] * s);
    }
    fn on_switch(&self, i: usize, c: &Contact, z: &mut [f64]) {
        el::toggle(self.n(), &self.k, i, c.v, z, self.nu[i] * self.s(c.v), false);
    }
    fn init_modes(&self, c: &Contact, z: &mut [f64]) {
        let s = self.s(c.v);
        el::init(self.n(), &self.k, c.v, z, |i| self.nu[i] * s);
    }
    fn clone_box(&self) -> Box<dyn FrictionModel> {
        Box::new(self.clone())
    }
}
