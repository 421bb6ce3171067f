//! A mass with friction and an applied force: `m ẍ = u − F − k x` (optional spring to ground).

use super::Plant;
use crate::core::{ParamError, ParamTable};

crate::param_table! {
    /// `[plant] type = "mass"`.
    pub struct MassParams ("mass") {
        m: f64 = 1.0; Positive, "kg", "mass";
        k: f64 = 0.0; NonNegative, "N/m", "spring to ground";
    }
}

/// Mass `m` [kg] on a rough surface, optional spring `k` [N/m] to a fixed point at `x = 0`.
/// States `[x, v]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mass {
    /// Mass `m` [kg].
    pub m: f64,
    /// Spring to ground `k` [N/m] (0: free mass).
    pub k: f64,
}

impl Mass {
    /// Validated constructor.
    pub fn new(m: f64, k: f64) -> Result<Self, ParamError> {
        Self::from_params(&MassParams { m, k })
    }
    /// From its checked table.
    pub fn from_params(p: &MassParams) -> Result<Self, ParamError> {
        p.check()?;
        Ok(Mass { m: p.m, k: p.k })
    }
}

impl Plant for Mass {
    fn dim(&self) -> usize {
        2
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into(), "v".into()]
    }
    fn velocity_index(&self) -> usize {
        1
    }
    fn contact_position(&self, x: &[f64]) -> f64 {
        x[0]
    }
    fn time_partial(&self, _t: f64, _x: &[f64], dt: &mut [f64]) -> bool {
        dt[..self.dim()].fill(0.0); // autonomous
        true
    }
    fn position_index(&self) -> Option<usize> {
        Some(0)
    }
    fn rhs(&self, _t: f64, x: &[f64], u: f64, friction: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        // times 1/m: off the rates' dependent chain (see `friction::shapes::stribeck_gauss`)
        dx[1] = (u - friction - self.k * x[0]) * (1.0 / self.m);
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jx: &mut [f64], du: &mut [f64], df: &mut [f64]) -> bool {
        super::second_order_jacobian(self.m, self.k, 0.0, jx, du, df);
        true
    }
    fn clone_box(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}
