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

/// The value as `Any`, for every `'static` type (a blanket implementation: implementors of
/// [`plant::Plant`] and [`friction::FrictionModel`], which have it as a supertrait, write
/// nothing). `FrictionSystem` downcasts its parts with it to hold the common pairs as concrete
/// types (`model/system/parts.rs`).
pub trait AsAny {
    /// `self` as `&dyn Any`.
    fn as_any(&self) -> &dyn std::any::Any;
}

impl<T: std::any::Any> AsAny for T {
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
