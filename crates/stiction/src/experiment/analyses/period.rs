//! `[analysis.period]`: the steady cycle of a stick-slip or hunting oscillation.
//!
//! The slip onsets are the upward crossings of the contact velocity through `velocity`
//! [m/s], located exactly on the dense output. The steady cycle is the trailing run of
//! intervals that agree with the last one to `rtol` ([`steady_cycle`]): start-up
//! transients are discarded (and counted), not averaged in. Its amplitude is the range of
//! the position over the steady window, from the exactly located turning points (velocity
//! zeros) inside it and the window's ends.

use super::{positive, velocity_index, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::analysis::period::{steady_cycle, SteadyCycle};
use crate::scenario::{Scenario, SpecError};
use serde::{Deserialize, Serialize};

/// The period analysis.
pub struct Period;

/// `[analysis.period]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeriodConfig {
    /// Slip onset: the velocity crosses this level upwards [m/s].
    pub velocity: f64,
    /// Relative agreement of a steady interval with the last one.
    #[serde(default = "default_rtol")]
    pub rtol: f64,
    /// Steady intervals needed to call the cycle converged.
    #[serde(default = "default_min_cycles")]
    pub min_cycles: usize,
}

fn default_rtol() -> f64 {
    1e-6
}
fn default_min_cycles() -> usize {
    2
}

/// The steady cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeriodResult {
    /// Period, spread, cycles used and discarded, window.
    #[serde(flatten)]
    pub steady: SteadyCycle,
    /// Smallest position over the steady window [m or rad].
    pub x_min: f64,
    /// Largest position over the steady window [m or rad].
    pub x_max: f64,
    /// Half the peak-to-peak range of the position, `(x_max − x_min)/2` [m or rad].
    pub amplitude: f64,
    /// Every slip onset (upward crossing) [s].
    pub slip_onsets: Vec<f64>,
    /// Every interval between onsets, transient included [s].
    pub intervals: Vec<f64>,
}

impl Analysis for Period {
    const NAME: &'static str = "period";
    const DOC: &'static str =
        "steady stick-slip / hunting cycle: period, spread, transient cycles discarded, amplitude";
    type Config = PeriodConfig;
    type Output = PeriodResult;

    fn prepare(cfg: &PeriodConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        let vi = velocity_index(sc, "a period")?;
        positive("velocity", cfg.velocity)?;
        if !(cfg.rtol.is_finite() && cfg.rtol > 0.0 && cfg.rtol < 1.0) {
            return Err(SpecError::at("rtol", format!("value {} is out of range: allowed (0, 1)", cfg.rtol)));
        }
        if cfg.min_cycles == 0 {
            return Err(SpecError::at("min_cycles", "value 0 is out of range: allowed [1, inf)"));
        }
        Ok(vec![Probe::level(vi, cfg.velocity), Probe::extremum(vi)])
    }

    fn evaluate(cfg: &PeriodConfig, run: &BaseRun<'_>) -> Result<PeriodResult, String> {
        let onsets: Vec<f64> = run.crossings[0].iter().filter(|c| c.up).map(|c| c.t).collect();
        let steady = steady_cycle(&onsets, cfg.rtol, cfg.min_cycles)
            .ok_or_else(|| format!("{} slip onset(s): a period needs at least two", onsets.len()))?;
        let xi = run.scenario.position_index;
        let at_onsets =
            run.crossings[0].iter().filter(|c| c.up && c.t >= steady.t_start && c.t <= steady.t_end);
        let turning = run.crossings[1].iter().filter(|c| c.t >= steady.t_start && c.t <= steady.t_end);
        let xs: Vec<f64> = at_onsets.chain(turning).map(|c| c.x[xi]).collect();
        let x_min = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let x_max = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(PeriodResult {
            steady,
            x_min,
            x_max,
            amplitude: 0.5 * (x_max - x_min),
            intervals: onsets.windows(2).map(|w| w[1] - w[0]).collect(),
            slip_onsets: onsets,
        })
    }
    fn summary_line(p: &PeriodResult) -> Option<String> {
        let c = &p.steady;
        Some(format!(
            "period {:.9} s over {} steady cycles ({} transient discarded{}), amplitude {:.6}",
            c.period_s,
            c.cycles,
            c.discarded,
            if c.converged { "" } else { "; NOT converged" },
            p.amplitude
        ))
    }
}
