//! The lecture's first-order drive (seeds/000, Part I): `J ẇ + D w + F(w, t) = u`, with
//! cases (i) no friction, (ii) `F = sgn(w)`, (iii) any friction model; `θ̇ = w` is carried
//! along for the contact position. The lecture uses `J = 1`.

use super::{non_negative, positive, Plant};
use crate::core::ParamError;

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
        positive("plant.j", j, "kg*m^2")?;
        non_negative("plant.d", d, "N*m*s/rad")?;
        Ok(FirstOrderDrive { j, d })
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
    fn rhs(&self, _t: f64, x: &[f64], u: f64, friction: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (u - self.d * x[1] - friction) / self.j;
    }
    fn clone_box(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}
