//! Models: friction laws, plants, inputs, and the system that joins them.

pub mod control;
pub mod friction;
pub mod input;
pub mod kinematic;
pub mod plant;
pub mod presets;
pub mod samples;
pub mod stick_slip;
pub mod system;
