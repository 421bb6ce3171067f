//! The stick-slip rig of the LuGre paper (Figs. 5-6): a mass pulled through a spring whose
//! far end moves at constant velocity, `m ẍ = k (y − x) + u − F`, `y = y0 + vp t`.
//! Paper values: `m = 1`, `k = 2 N/m`, `vp = 0.1 m/s`.

use super::{positive, Plant};
use crate::core::ParamError;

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
        positive("plant.m", m, "kg")?;
        positive("plant.k", k, "N/m")?;
        if !vp.is_finite() {
            return Err(ParamError::OutOfRange {
                name: "plant.vp".into(),
                value: vp,
                allowed: "finite".into(),
                unit: "m/s",
            });
        }
        if !y0.is_finite() {
            return Err(ParamError::OutOfRange {
                name: "plant.y0".into(),
                value: y0,
                allowed: "finite".into(),
                unit: "m",
            });
        }
        Ok(StickSlipRig { m, k, vp, y0 })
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
    fn rhs(&self, t: f64, x: &[f64], u: f64, friction: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (self.k * (self.y(t) - x[0]) + u - friction) / self.m;
    }
    fn clone_box(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}
