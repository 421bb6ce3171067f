//! `[analysis.stuck]`: the intervals a contact with set-valued friction (Coulomb-type with
//! true stick) spends stuck, from the located `stick` and `slip` events of the mode machine:
//! each interval, their count, total, longest and mean duration, the fraction of the run
//! stuck, and whether the run starts and ends stuck (a PD/PID drive with Coulomb friction
//! coming to rest away from its target; hunting's dwell at the turning points). Event
//! times are exact (located on the dense output), so the durations are too.

use super::{velocity_index, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::scenario::{Scenario, SpecError};
use serde::{Deserialize, Serialize};

/// The stuck-interval analysis.
pub struct Stuck;

/// `[analysis.stuck]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StuckConfig {
    /// Intervals shorter than this are not counted [s] (default 0: every one).
    #[serde(default)]
    pub min_duration: f64,
}

/// The stuck intervals of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StuckResult {
    /// `[t_stick, t_slip]` of each interval [s] (the last ends at the run's end if it ends stuck).
    pub intervals: Vec<[f64; 2]>,
    /// Number of intervals counted.
    pub count: usize,
    /// Total time stuck [s].
    pub total_s: f64,
    /// Longest interval [s].
    pub longest_s: f64,
    /// Mean interval [s] (0 without intervals).
    pub mean_s: f64,
    /// Fraction of the run's span spent stuck.
    pub fraction: f64,
    /// Stuck from the start (at rest with the applied force inside the break-away bound).
    pub starts_stuck: bool,
    /// Still stuck at the end.
    pub ends_stuck: bool,
    /// Position at the end [m or rad] (the rest position when `ends_stuck`).
    pub final_x: f64,
    /// The position held in each counted interval [m or rad].
    pub rest_x: Vec<f64>,
    /// Under feedback control to a constant reference `r`: the ratio of successive rest
    /// errors, `(rest_x[k+1] − r)/(rest_x[k] − r)` (PID + Coulomb: a constant ratio, each
    /// rest error a fixed fraction of the last — positive when the mass creeps up from one
    /// side, negative when it overshoots); empty otherwise.
    pub rest_error_ratios: Vec<f64>,
    /// Under feedback control to a constant reference `r`: the rest error `rest_x[k] − r` of
    /// each counted interval [m or rad]; empty otherwise.
    pub rest_errors: Vec<f64>,
}

impl Analysis for Stuck {
    const NAME: &'static str = "stuck";
    const DOC: &'static str =
        "stuck intervals of set-valued friction: count, durations, total, longest, rest at the end";
    type Config = StuckConfig;
    type Output = StuckResult;

    fn prepare(cfg: &StuckConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        velocity_index(sc, "stuck intervals")?;
        if !(cfg.min_duration.is_finite() && cfg.min_duration >= 0.0) {
            return Err(SpecError::at(
                "min_duration",
                format!("value {} is out of range: allowed [0, inf) s", cfg.min_duration),
            ));
        }
        // set-valued: the model as resolved has a break-away bound (the mode machine stops it)
        let values: Vec<f64> = sc.friction_params.iter().map(|p| p.1).collect();
        let set_valued = crate::model::friction::registry::find(&sc.friction_name)
            .is_some_and(|e| (e.build)(0, &values).is_ok_and(|m| m.static_limit().is_some()));
        if !set_valued {
            return Err(SpecError::at(
                "",
                format!(
                    "model `{}` has no true stick (no stick/slip events); use a set-valued map such as coulomb, coulomb_viscous or stribeck",
                    sc.friction_name
                ),
            ));
        }
        Ok(Vec::new())
    }

    fn evaluate(cfg: &StuckConfig, run: &BaseRun<'_>) -> Result<StuckResult, String> {
        if run.event_count > run.events.len() as u64 {
            return Err(format!(
                "{} events, more than the {} kept: the intervals would be incomplete",
                run.event_count,
                run.events.len()
            ));
        }
        let sc = run.scenario;
        let vi = velocity_index(sc, "stuck intervals").map_err(|e| e.message)?;
        let xi = sc.position_index;
        let marks: Vec<(f64, bool, f64)> = run
            .events
            .iter()
            .filter_map(|e| match e.kind {
                "stick" => Some((e.t, true, e.x[xi])),
                "slip" => Some((e.t, false, e.x[xi])),
                _ => None,
            })
            .collect();
        let t_end = run.report.t;
        // started stuck: the first mark is a slip, or there is none and the contact never moved
        let starts_stuck = match marks.first() {
            Some(&(_, stick, _)) => !stick,
            None => sc.x0[vi] == 0.0 && run.report.x[vi] == 0.0,
        };
        // (interval, position held)
        let mut stuck = Vec::new();
        let mut open = starts_stuck.then_some((sc.t0, sc.x0[xi]));
        for &(t, stick, x) in &marks {
            match (stick, open) {
                (true, None) => open = Some((t, x)),
                (false, Some((a, xa))) => {
                    stuck.push(([a, t], xa));
                    open = None;
                }
                _ => {}
            }
        }
        let ends_stuck = open.is_some();
        if let Some((a, xa)) = open {
            stuck.push(([a, t_end], xa));
        }
        stuck.retain(|([a, b], _)| b - a >= cfg.min_duration);
        let (intervals, rest_x): (Vec<[f64; 2]>, Vec<f64>) = stuck.into_iter().unzip();
        let rest_errors: Vec<f64> = match (&sc.spec.controller, &sc.spec.reference) {
            (Some(_), crate::scenario::spec::InputSpec::Constant(r)) => {
                rest_x.iter().map(|x| x - r.value).collect()
            }
            _ => Vec::new(),
        };
        let rest_error_ratios = rest_errors.windows(2).map(|w| w[1] / w[0]).collect();
        let d: Vec<f64> = intervals.iter().map(|[a, b]| b - a).collect();
        let total_s: f64 = d.iter().sum();
        Ok(StuckResult {
            count: d.len(),
            total_s,
            longest_s: d.iter().copied().fold(0.0, f64::max),
            mean_s: if d.is_empty() { 0.0 } else { total_s / d.len() as f64 },
            fraction: total_s / (t_end - sc.t0).max(f64::MIN_POSITIVE),
            starts_stuck,
            ends_stuck,
            final_x: run.report.x[sc.position_index],
            intervals,
            rest_x,
            rest_error_ratios,
            rest_errors,
        })
    }
}
