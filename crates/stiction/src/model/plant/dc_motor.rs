//! A brushed DC motor position drive (the dissertation's set-up, seeds/001): armature
//! resistance `R`, optional inductance `L`, torque constant `Km`, inertia `J`, viscous `b`;
//! the input is the armature voltage `V` (the H-bridge limit is the actuator saturation, its
//! PWM resolution the actuator's duty-cycle levels). Friction torque (e.g. Coulomb
//! `τC = Km i0` from the no-load current) acts on the shaft.
//!
//! `L = 0`: `J ω̇ = Km (V − Km ω)/R − b ω − τf` (states `[phi, w]`) — i.e. the sampled drive
//! `J φ̈ + (b + Km²/R) φ̇ + τf = (Km/R) V` of the exact map;
//! `L > 0`: `L i̇ = V − R i − Km ω`, `J ω̇ = Km i − b ω − τf` (states `[phi, w, i]`).

use super::Plant;
use crate::core::{ParamError, ParamTable, REQUIRED};

crate::param_table! {
    /// `[plant] type = "dc_motor"`.
    pub struct DcMotorParams ("dc_motor") {
        r: f64 = REQUIRED; Positive, "ohm", "armature resistance";
        l: f64 = 0.0; NonNegative, "H", "armature inductance (0: neglected)";
        km: f64 = REQUIRED; Positive, "N*m/A", "torque constant";
        j: f64 = REQUIRED; Positive, "kg*m^2", "rotor and load inertia";
        b: f64 = 0.0; NonNegative, "N*m*s/rad", "viscous friction";
    }
}

/// DC motor drive.
#[derive(Debug, Clone, PartialEq)]
pub struct DcMotor {
    /// Armature resistance `R` [Ω].
    pub r: f64,
    /// Armature inductance `L` [H] (0: neglected).
    pub l: f64,
    /// Torque (and back-EMF) constant `Km` [N·m/A].
    pub km: f64,
    /// Rotor + load inertia `J` [kg·m²].
    pub j: f64,
    /// Viscous friction `b` [N·m·s/rad].
    pub b: f64,
}

impl DcMotor {
    /// Validated constructor.
    pub fn new(r: f64, l: f64, km: f64, j: f64, b: f64) -> Result<Self, ParamError> {
        Self::from_params(&DcMotorParams { r, l, km, j, b })
    }
    /// From its checked table.
    pub fn from_params(p: &DcMotorParams) -> Result<Self, ParamError> {
        p.check()?;
        Ok(DcMotor { r: p.r, l: p.l, km: p.km, j: p.j, b: p.b })
    }
    /// Equivalent viscous damping `b + Km²/R` [N·m·s/rad] of the `L = 0` model.
    pub fn damping(&self) -> f64 {
        self.b + self.km * self.km / self.r
    }
}

impl Plant for DcMotor {
    fn dim(&self) -> usize {
        if self.l > 0.0 {
            3
        } else {
            2
        }
    }
    fn state_names(&self) -> Vec<String> {
        let mut n = vec!["phi".to_string(), "w".to_string()];
        if self.l > 0.0 {
            n.push("i".into());
        }
        n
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
        let current = if self.l > 0.0 { x[2] } else { (u - self.km * x[1]) / self.r };
        dx[1] = (self.km * current - self.b * x[1] - friction) / self.j;
        if self.l > 0.0 {
            dx[2] = (u - self.r * x[2] - self.km * x[1]) / self.l;
        }
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jx: &mut [f64], du: &mut [f64], df: &mut [f64]) -> bool {
        let n = self.dim();
        jx[..n * n].fill(0.0);
        du[..n].fill(0.0);
        df[..n].fill(0.0);
        jx[1] = 1.0; // ẋ = v
        df[1] = -1.0 / self.j;
        if self.l > 0.0 {
            // J v̇ = km i − b v − F,  L i̇ = u − R i − km v
            jx[n + 1] = -self.b / self.j;
            jx[n + 2] = self.km / self.j;
            jx[2 * n + 1] = -self.km / self.l;
            jx[2 * n + 2] = -self.r / self.l;
            du[2] = 1.0 / self.l;
        } else {
            // i = (u − km v)/R
            jx[n + 1] = -(self.km * self.km / self.r + self.b) / self.j;
            du[1] = self.km / (self.r * self.j);
        }
        true
    }
    fn clone_box(&self) -> Box<dyn Plant> {
        Box::new(self.clone())
    }
}
