//! The lowest layer: the ODE boundary shared by `solve`, `model` and `sim`, plus parameter
//! specifications and their validation.

pub mod params;
pub mod seeded;
pub mod system;
pub mod table;
pub mod units;

pub use params::{ParamError, ParamSpec};
pub use system::{EventAction, OdeSystem};
pub use table::{Bound, ParamTable, REQUIRED};
