//! # stiction — friction in feedback-controlled drives
//!
//! Layers (the dependency direction is the architecture, see `ARCHITECTURE.md`):
//!
//! * [`core`]  — the [`core::OdeSystem`] boundary, statuses, parameter specs and errors.
//! * [`solve`] — steppers (explicit Runge–Kutta tableaus as data, a Rosenbrock-W method for
//!   stiff friction), step-size control, root finding. Knows nothing of friction.
//! * [`model`] — friction models behind [`model::friction::FrictionModel`], plants, inputs,
//!   and [`model::system::FrictionSystem`] which joins them into an `OdeSystem` with the
//!   stick/slip mode machine written once. Knows nothing of steppers.
//! * [`sim`]   — the one [`sim::Simulator`] loop: events, stop instants, recording, status.
//! * [`analysis`] — numerics on runs: exact crossings, periods, FRF, the exact sampled-data map.
//! * [`scenario`] — experiment files: the typed spec and its build into a runnable system.
//! * [`experiment`] — the run API: [`Experiment`] (file, text or spec; any parameter by its
//!   path), [`RunResult`] (columns, events, status, statistics, parameters, typed analyses),
//!   and the analysis registry ([`analyses`]).
//! * `report` (default feature `report`) — writes results: CSV/Parquet, JSON, PNG/SVG.
//!
//! ```
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/coulomb_oscillator.toml");
//! let r = stiction::Experiment::from_file(path)?.with("plant.m", 2.0)?.run()?;
//! assert!(r.status.is_success() && r.events.count > 0);
//! # Ok::<(), stiction::SpecError>(())
//! ```
//!
//! Sign convention: the friction force `F` opposes the motion, `m ẍ = u − F − …`; positive
//! `F` opposes positive relative velocity `v`; in steady sliding `F·v ≥ 0`.
//!
//! Units are written in brackets after a quantity, `[N]`, `[m/s]`; rustdoc would read them
//! as links, hence the allowance below.

#![allow(rustdoc::broken_intra_doc_links)]
#![warn(missing_docs)]

pub mod analysis;
pub mod core;
pub mod experiment;
pub mod identify;
pub mod model;
#[cfg(feature = "report")]
pub mod report;
pub mod scenario;
pub mod sim;
pub mod solve;

pub use experiment::analyses;
pub use experiment::{Column, Experiment, Parameter, Run, RunResult};
pub use model::friction::FrictionModel;
pub use scenario::SpecError;
pub use sim::Status;
/// A parameter value for [`Experiment::with`] (a number, string, boolean or array).
pub use toml::Value;
