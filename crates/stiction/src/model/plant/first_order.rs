//! The lecture's first-order drive (seeds/000, Part I): `J ẇ + D w + F(w, t) = u`, with
//! cases (i) no friction, (ii) `F = sgn(w)`, (iii) any friction model; `θ̇ = w` is carried
//! along for the contact position. The lecture uses `J = 1`.

use super::Plant;
use crate::core::{ParamError, ParamTable};

crate::param_table! {
    /// `[plant] type = "first_order_drive"`.
    pub struct FirstOrderDriveParams ("first_order_drive") {
        j: f64 = 1.0; Positive, "kg*m^2", "inertia";
        d: f64 = 0.0; NonNegative, "N*m*s/rad", "linear damping";
    }
}

/// First-order drive. States `[theta, w]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FirstOrderDrive {
    /// Inertia `J` [kg·m²] (1 in the lecture).
    pub j: f64,
    /// Linear damping `D` [N·m·s/rad].
    pub d: f64,
}

impl FirstOrderDrive {
    /// Validated constructor.
    pub fn new(j: f64, d: f64) -> Result<Self, ParamError> {
        Self::from_params(&FirstOrderDriveParams { j, d })
    }
    /// From its checked table.
    pub fn from_params(p: &FirstOrderDriveParams) -> Result<Self, ParamError> {
        p.check()?;
        Ok(FirstOrderDrive { j: p.j, d: p.d })
    }
}

impl Plant for FirstOrderDrive {
    fn dim(&self) -> usize {
        2
    }
    fn state_names(&self) -> Vec<String> {
        vec!["theta".into(), "w".into()]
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
        dx[1] = (u - self.d * x[1] - friction) / self.j;
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jx: &mut [f64], du: &mut [f64], df: &mut [f64]) -> bool {
        super::second_order_jacobian(self.j, 0.0, self.d, jx, du, df);
        true
    }
    fn clone_box(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}
