//! Maxwell-slip friction (Lampaert, Al-Bender, Swevers, IEEE TAC 48(11), 2003; the
//! rate-independent limit of GMS, Al-Bender et al. 2005):
//!
//! `N` elasto-slide elements in parallel, element `i` with stiffness `k_i` [N/m] and slip
//! force `w_i` [N]: `F = Σ k_i z_i + σ2 v`; a stuck element has `dz_i/dt = v`, a slipping one
//! is held at `|k_i z_i| = w_i` until the motion reverses. Presliding obeys Masing's rule:
//! virgin curve `F_v(x) = Σ min(k_i x, w_i)`, reversal branches `F = F_r − 2 F_v((x_r − x)/2)`.

use super::slip_elements as el;
use super::{sgn, Contact, FrictionModel, ParamError, ParamSpec};
use crate::core::params::validate;

/// Maxwell-slip model with `N` elements. Flat parameters `[k_1..k_N, w_1..w_N, sigma2]`.
#[derive(Debug, Clone, PartialEq)]
pub struct MaxwellSlip {
    /// Element stiffnesses `k_i` [N/m].
    pub k: Vec<f64>,
    /// Element slip forces `w_i` [N].
    pub w: Vec<f64>,
    /// Viscous coefficient `σ2` [N·s/m].
    pub sigma2: f64,
}

impl MaxwellSlip {
    /// Validated constructor.
    pub fn new(k: Vec<f64>, w: Vec<f64>, sigma2: f64) -> Result<Self, ParamError> {
        let n = k.len();
        let mut p = k;
        p.extend(w);
        p.push(sigma2);
        Self::from_values(n, &p)
    }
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
        validate("maxwell_slip", &Self::spec(n), p)?;
        Ok(MaxwellSlip { k: p[..n].to_vec(), w: p[n..2 * n].to_vec(), sigma2: p[2 * n] })
    }
    /// Parameter specifications for `n` elements.
    pub fn spec(n: usize) -> Vec<ParamSpec> {
        let mut s: Vec<ParamSpec> =
            (1..=n).map(|i| ParamSpec::positive(&format!("k{i}"), "N/m", "element stiffness")).collect();
        s.extend((1..=n).map(|i| ParamSpec::positive(&format!("w{i}"), "N", "element slip force")));
        s.push(ParamSpec::non_negative("sigma2", "N*s/m", "viscous friction coefficient"));
        s
    }
    /// Number of elements.
    pub fn n(&self) -> usize {
        self.k.len()
    }
    /// Masing virgin curve `F_v(x) = Σ min(k_i |x|, w_i) sgn x` [N] (rate-independent part).
    pub fn virgin_curve(&self, x: f64) -> f64 {
        sgn(x) * self.k.iter().zip(&self.w).map(|(k, w)| (k * x.abs()).min(*w)).sum::<f64>()
    }
}

impl Default for MaxwellSlip {
    fn default() -> Self {
        MaxwellSlip { k: vec![2e5, 1e5, 5e4, 2.5e4], w: vec![0.1, 0.2, 0.3, 0.4], sigma2: 0.0 }
    }
}

impl FrictionModel for MaxwellSlip {
    fn name(&self) -> &'static str {
        "maxwell_slip"
    }
    fn n_states(&self) -> usize {
        2 * self.n()
    }
    fn state_names(&self) -> Vec<String> {
        el::names("ms", self.n())
    }
    fn stored_energy(&self, z: &[f64]) -> Option<f64> {
        Some(el::stored_energy(self.n(), &self.k, z))
    }
    fn force(&self, c: &Contact, z: &[f64]) -> f64 {
        el::spring_force(self.n(), &self.k, z) + self.sigma2 * c.v
    }
    fn derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) {
        el::derivatives(self.n(), c.v, z, dz, |_, _, _| 0.0);
    }
    fn steady_force(&self, v: f64) -> f64 {
        sgn(v) * self.w.iter().sum::<f64>() + self.sigma2 * v
    }
    fn params(&self) -> Vec<ParamSpec> {
        Self::spec(self.n())
    }
    fn values(&self) -> Vec<f64> {
        let mut p = self.k.clone();
        p.extend(&self.w);
        p.push(self.sigma2);
        p
    }
    fn with_values(&self, values: &[f64]) -> Result<Box<dyn FrictionModel>, ParamError> {
        Ok(Box::new(Self::from_values(self.n(), values)?))
    }
    fn n_switches(&self) -> usize {
        self.n()
    }
    fn switches(&self, c: &Contact, z: &[f64], g: &mut [f64]) {
        el::switches(self.n(), &self.k, c.v, z, g, |i| self.w[i]);
    }
    fn on_switch(&self, i: usize, c: &Contact, z: &mut [f64]) {
        el::toggle(self.n(), &self.k, i, c.v, z, self.w[i], true);
    }
    fn init_modes(&self, c: &Contact, z: &mut [f64]) {
        el::init(self.n(), &self.k, c.v, z, |i| self.w[i]);
    }
    fn clone_box(&self) -> Box<dyn FrictionModel> {
        Box::new(self.clone())
    }
}
