//! `[analysis.breakaway]`: the instant the contact breaks away — the contact velocity first
//! crosses `velocity` [m/s] upwards (located exactly) — with the applied and the friction
//! force there (LuGre paper Fig. 4: break-away force against the force rate).

use super::{positive, velocity_index, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::scenario::{Scenario, SpecError};
use serde::{Deserialize, Serialize};

/// The break-away analysis.
pub struct Breakaway;

/// `[analysis.breakaway]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BreakawayConfig {
    /// The contact has broken away when its velocity exceeds this level [m/s].
    pub velocity: f64,
}

/// The break-away instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BreakawayResult {
    /// Time [s].
    pub t: f64,
    /// Applied force at that instant (what friction must balance to hold) [N].
    pub applied_force: f64,
    /// Friction force at that instant [N].
    pub friction_force: f64,
}

impl Analysis for Breakaway {
    const NAME: &'static str = "breakaway";
    const DOC: &'static str = "first instant the velocity exceeds a level, with applied and friction force";
    type Config = BreakawayConfig;
    type Output = BreakawayResult;

    fn prepare(cfg: &BreakawayConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        let vi = velocity_index(sc, "a break-away")?;
        positive("velocity", cfg.velocity)?;
        Ok(vec![Probe::level(vi, cfg.velocity)])
    }

    fn evaluate(cfg: &BreakawayConfig, run: &BaseRun<'_>) -> Result<BreakawayResult, String> {
        let c = run.crossings[0]
            .iter()
            .find(|c| c.up)
            .ok_or_else(|| format!("the velocity never exceeded {} m/s", cfg.velocity))?;
        let sc = run.scenario;
        let col = |name: &str| sc.system.output_names().iter().position(|n| n == name);
        let (Some(ia), Some(ifr)) = (col("f_applied"), col("friction")) else {
            return Err("the system has no applied/friction force outputs".into());
        };
        Ok(BreakawayResult { t: c.t, applied_force: c.y[ia], friction_force: c.y[ifr] })
    }
    fn summary_line(b: &BreakawayResult) -> Option<String> {
        Some(format!(
            "break-away at t = {:.6} s: applied {:.6}, friction {:.6}",
            b.t, b.applied_force, b.friction_force
        ))
    }
}
