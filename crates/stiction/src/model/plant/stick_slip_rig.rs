//! The stick-slip rig of the LuGre paper (Figs. 5-6): a mass pulled through a spring whose
//! far end moves at constant velocity, `m ẍ = k (y − x) + u − F`, `y = y0 + vp t`.
//! Paper values: `m = 1`, `k = 2 N/m`, `vp = 0.1 m/s`.

use super::Plant;
use crate::core::{ParamError, ParamTable};

crate::param_table! {
    /// `[plant] type = "stick_slip_rig"` (defaults: the paper's rig).
    pub struct StickSlipRigParams ("stick_slip_rig") {
        m: f64 = 1.0; Positive, "kg", "mass";
        k: f64 = 2.0; Positive, "N/m", "spring stiffness";
        vp: f64 = 0.1; Finite, "m/s", "pulling velocity of the spring end";
        y0: f64 = 0.0; Finite, "m", "spring end at t = 0";
    }
}

/// Stick-slip rig. States `[x, v]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StickSlipRig {
    /// Mass `m` [kg].
    pub m: f64,
    /// Spring stiffness `k` [N/m].
    pub k: f64,
    /// Pulling velocity `vp` [m/s].
    pub vp: f64,
    /// Spring end position at `t = 0`, `y0` [m].
    pub y0: f64,
}

impl StickSlipRig {
    /// Validated constructor.
    pub fn new(m: f64, k: f64, vp: f64, y0: f64) -> Result<Self, ParamError> {
        Self::from_params(&StickSlipRigParams { m, k, vp, y0 })
    }
    /// From its checked table.
    pub fn from_params(p: &StickSlipRigParams) -> Result<Self, ParamError> {
        p.check()?;
        Ok(StickSlipRig { m: p.m, k: p.k, vp: p.vp, y0: p.y0 })
    }
    /// The paper's rig: `m = 1`, `k = 2`, `vp = 0.1`.
    pub fn paper() -> Self {
        StickSlipRig { m: 1.0, k: 2.0, vp: 0.1, y0: 0.0 }
    }
    /// Spring end position `y(t)` [m].
    pub fn y(&self, t: f64) -> f64 {
        self.y0 + self.vp * t
    }
}

impl Plant for StickSlipRig {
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
        // v̇ = (k (y0 + vp t − x) + u − F)/m
        dt[..2].copy_from_slice(&[0.0, self.k * self.vp / self.m]);
        true
    }
    fn position_index(&self) -> Option<usize> {
        Some(0)
    }
    fn rhs(&self, t: f64, x: &[f64], u: f64, friction: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        // times 1/m: off the rates' dependent chain (see `friction::shapes::stribeck_gauss`)
        dx[1] = (self.k * (self.y(t) - x[0]) + u - friction) * (1.0 / self.m);
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jx: &mut [f64], du: &mut [f64], df: &mut [f64]) -> bool {
        super::second_order_jacobian(self.m, self.k, 0.0, jx, du, df);
        true
    }
    fn clone_box(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}
