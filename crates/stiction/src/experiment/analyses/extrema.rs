//! `[analysis.extrema]`: the turning points of the position — the contact velocity crossing
//! zero, located exactly as events (`maximum`, `minimum` in the event log) for any plant,
//! with or without friction. A contact held stuck at `v = 0` is a turning point only where
//! the motion reverses across the stuck interval; its position is the stuck position.

use super::{velocity_index, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::scenario::{Scenario, SpecError};
use serde::{Deserialize, Serialize};

/// The turning-point analysis.
pub struct Extrema;

/// `[analysis.extrema]` (no keys yet: `[analysis.extrema]` alone switches it on).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtremaConfig {}

/// One turning point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TurningPoint {
    /// Time [s].
    pub t: f64,
    /// `true` for a maximum of the position, `false` for a minimum.
    pub maximum: bool,
    /// Position there [m or rad].
    pub x: f64,
}

impl Analysis for Extrema {
    const NAME: &'static str = "extrema";
    const DOC: &'static str = "turning points of the position (velocity zeros), located as events";
    type Config = ExtremaConfig;
    type Output = Vec<TurningPoint>;

    fn prepare(_: &ExtremaConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        Ok(vec![Probe::extremum(velocity_index(sc, "turning points")?)])
    }

    fn evaluate(_: &ExtremaConfig, run: &BaseRun<'_>) -> Result<Vec<TurningPoint>, String> {
        let xi = run.scenario.position_index;
        Ok(run.crossings[0].iter().map(|c| TurningPoint { t: c.t, maximum: !c.up, x: c.x[xi] }).collect())
    }
}
