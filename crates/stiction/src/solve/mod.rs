//! Steppers and their support: explicit Runge–Kutta methods as data ([`tableau`]), a
//! Rosenbrock-W method for stiff friction ([`rosenbrock`]), error norms and step-size
//! control ([`control`]), root finding for events ([`root`]). Knows nothing of friction.

pub mod control;
pub(crate) mod erk;
pub(crate) mod linalg;
pub(crate) mod rodas;
pub(crate) mod root;
pub(crate) mod rosenbrock;
mod rosenbrock_tableaus;
pub(crate) mod tableau;

use crate::core::OdeSystem;
pub use control::{StepControl, Tolerance};

/// Counters of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected step attempts (error too large or non-finite trial state).
    pub rejected: u64,
    /// Right-hand-side evaluations (Jacobian columns included).
    pub rhs_evals: u64,
    /// Jacobian evaluations (Rosenbrock only).
    pub jacobians: u64,
    /// LU factorisations (Rosenbrock only).
    pub factorizations: u64,
    /// Replayed steps ([`StepGrid::Replay`](crate::sim::StepGrid::Replay)) whose error
    /// estimate exceeded ten times the tolerance: steps an adaptive run would have rejected
    /// by a wide margin, i.e. the replayed grid does not suit this system there.
    pub over_tolerance: u64,
}

/// The integration methods offered (a closed set: the tableau or the stiff scheme).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Explicit Euler, order 1, fixed step.
    Euler,
    /// Heun (explicit trapezoid), order 2, fixed step.
    Heun,
    /// Classical Runge–Kutta, order 4, fixed step.
    Rk4,
    /// Bogacki–Shampine 3(2), adaptive, FSAL.
    Bs3,
    /// Dormand–Prince 5(4), adaptive, FSAL, 4th-order dense output.
    Dp5,
    /// Rosenbrock-W ROS34PW2 (Rang & Angermann 2005), order 3(2), L-stable, adaptive;
    /// the default for stiff friction (LuGre, GMS).
    Ros34pw2,
    /// Rosenbrock RODASP (Steinebach 1995), order 4(3), L-stable, stiffly accurate, adaptive,
    /// a Jacobian per step: fewer steps than ROS34PW2 at tight tolerances.
    Rodasp,
    /// Rosenbrock Rodas5P (Steinebach 2023), order 5(4), L-stable, stiffly accurate,
    /// adaptive, a Jacobian per step, order-4 dense output from its stages: the fewest steps
    /// of the stiff methods at tight tolerances. Not a W-method: with a differenced Jacobian
    /// at rtol ≲ 1e-10 the difference's error shows in its error estimate (extra rejections).
    Rodas5p,
}

impl Method {
    /// All methods, for listings and conformance tests.
    pub const ALL: [Method; 8] = [
        Method::Euler,
        Method::Heun,
        Method::Rk4,
        Method::Bs3,
        Method::Dp5,
        Method::Ros34pw2,
        Method::Rodasp,
        Method::Rodas5p,
    ];

    /// Name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Euler => "euler",
            Method::Heun => "heun",
            Method::Rk4 => "rk4",
            Method::Bs3 => "bs3",
            Method::Dp5 => "dp5",
            Method::Ros34pw2 => "ros34pw2",
            Method::Rodasp => "rodasp",
            Method::Rodas5p => "rodas5p",
        }
    }
    /// Classical order of the propagated solution.
    pub fn order(self) -> u32 {
        match self {
            Method::Euler => 1,
            Method::Heun => 2,
            Method::Rk4 => 4,
            Method::Bs3 => 3,
            Method::Dp5 => 5,
            Method::Ros34pw2 => 3,
            Method::Rodasp => 4,
            Method::Rodas5p => 5,
        }
    }
    /// Whether the method controls its step size from an embedded error estimate.
    pub fn is_adaptive(self) -> bool {
        matches!(self, Method::Bs3 | Method::Dp5 | Method::Ros34pw2 | Method::Rodasp | Method::Rodas5p)
    }
}

/// One-step method with dense output over its last accepted step.
pub trait Stepper {
    /// Exponent order `q` for the step-size law `h ∝ err^(−1/(q+1))` (the lower order of the
    /// embedded pair); `None` for fixed-step methods.
    fn error_order(&self) -> Option<u32>;

    /// Start afresh at `(t, x)`: after initialisation, an event or a stop instant.
    fn restart<S: OdeSystem + ?Sized>(&mut self, sys: &S, t: f64, x: &[f64], stats: &mut Stats);

    /// Attempt a step of size `h` from `(t, x)` (the current point). Writes the trial state to
    /// `x_new` and returns the scaled error norm (0 for fixed-step methods).
    fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        x: &[f64],
        h: f64,
        x_new: &mut [f64],
        tol: &Tolerance,
        stats: &mut Stats,
    ) -> f64;

    /// The last attempt is accepted; prepare dense output and the next step.
    fn accept<S: OdeSystem + ?Sized>(&mut self, sys: &S, t_new: f64, x_new: &[f64], stats: &mut Stats);

    /// Dense output at `t + θ h` (θ ∈ [0, 1]) of the last accepted step.
    fn dense(&self, theta: f64, out: &mut [f64]);
}

/// Cubic Hermite interpolation from both ends of a step (order 3 in θ·h), the dense output
/// of methods without a dedicated one.
pub fn hermite(theta: f64, h: f64, x0: &[f64], f0: &[f64], x1: &[f64], f1: &[f64], out: &mut [f64]) {
    let t = theta;
    let h00 = (1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t);
    let h10 = t * (1.0 - t) * (1.0 - t);
    let h01 = t * t * (3.0 - 2.0 * t);
    let h11 = t * t * (t - 1.0);
    for i in 0..out.len() {
        out[i] = h00 * x0[i] + h * h10 * f0[i] + h01 * x1[i] + h * h11 * f1[i];
    }
}
