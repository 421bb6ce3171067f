//! Plants: the mechanics around one friction contact. A plant never calls friction; the
//! system hands it the friction force.

mod dc_motor;
mod first_order;
mod mass;
mod stick_slip_rig;

pub use dc_motor::{DcMotor, DcMotorParams};
pub use first_order::{FirstOrderDrive, FirstOrderDriveParams};
pub use mass::{Mass, MassParams};
pub use stick_slip_rig::{StickSlipRig, StickSlipRigParams};

/// Mechanics with one friction contact whose relative velocity is a state.
pub trait Plant: super::AsAny + Send + Sync + std::fmt::Debug {
    /// Number of states.
    fn dim(&self) -> usize;
    /// State names.
    fn state_names(&self) -> Vec<String>;
    /// Index of the state that is the contact's relative velocity.
    fn velocity_index(&self) -> usize;
    /// `∂rhs/∂t` at fixed `x`, `u` and friction into `dt` (length `dim`): the explicit time
    /// dependence of the plant itself (the rig's moving spring end). `false` where not given.
    fn time_partial(&self, _t: f64, _x: &[f64], _dt: &mut [f64]) -> bool {
        false
    }
    /// The state that is the contact position, if it is one state (then
    /// `contact_position(x) = x[i]` and the system reads it directly).
    fn position_index(&self) -> Option<usize> {
        None
    }
    /// Contact relative position from the state.
    fn contact_position(&self, x: &[f64]) -> f64;
    /// `dx = f(t, x)` given the actuator input `u` and the friction force `friction`
    /// (opposing positive velocity). Must be affine in `friction` with a negative
    /// coefficient on the velocity row (friction decelerates).
    fn rhs(&self, t: f64, x: &[f64], u: f64, friction: f64, dx: &mut [f64]);
    /// Analytic partials of `rhs` at `(t, x)`: `jx = ∂rhs/∂x` (row-major `dim × dim`),
    /// `du = ∂rhs/∂u` and `df = ∂rhs/∂friction` (length `dim` each). `false` where the plant
    /// has none. (The contact position's partials follow from [`Plant::position_index`].)
    fn jacobian(&self, _t: f64, _x: &[f64], _jx: &mut [f64], _du: &mut [f64], _df: &mut [f64]) -> bool {
        false
    }
    /// Clone into a box.
    fn clone_box(&self) -> Box<dyn Plant>;
}

/// Partials of the two-state plants `[x, v]` with `inertia · v̇ = gain_u u − F − k x − d v`
/// (mass, stick-slip rig, first-order drive), in the layout of [`Plant::jacobian`].
fn second_order_jacobian(inertia: f64, k: f64, d: f64, jx: &mut [f64], du: &mut [f64], df: &mut [f64]) {
    jx[..4].copy_from_slice(&[0.0, 1.0, -k / inertia, -d / inertia]);
    du[..2].copy_from_slice(&[0.0, 1.0 / inertia]);
    df[..2].copy_from_slice(&[0.0, -1.0 / inertia]);
}

impl Clone for Box<dyn Plant> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
