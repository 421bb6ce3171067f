//! `[analysis.limit_cycle]`: a limit cycle (stick-slip, hunting) located by shooting on the
//! Poincaré section `v = velocity` (upward: slip onset), with its period and characteristic
//! multipliers ([`crate::analysis::shooting`]: Newton on the return map, multipliers from a
//! finite-difference Jacobian of the map in section coordinates).
//!
//! The start is the state at a slip onset of the base run (`from_onset`, default the last
//! one), so a run that only approaches the cycle is enough; the return-map runs use the
//! run's solver at the tolerance `rtol` (tighter than the difference step `fd_step`). The
//! system must be autonomous: continuous control (no `[sampling]`, whose clock phase would be
//! a state of its own) and constant input and reference.

use super::{positive, velocity_index, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::analysis::shooting::{shoot, ReturnMap, ShootingOptions};
use crate::scenario::spec::InputSpec;
use crate::scenario::{Scenario, SpecError};
use crate::solve::Tolerance;
use serde::{Deserialize, Serialize};

/// The limit-cycle analysis.
pub struct LimitCycle;

/// `[analysis.limit_cycle]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitCycleConfig {
    /// The section: the velocity crosses this level upwards [m/s].
    pub velocity: f64,
    /// Which slip onset of the base run to start from (0: the first; negative: from the end,
    /// -1 the last).
    #[serde(default = "last")]
    pub from_onset: i64,
    /// Most Newton iterations (default 12).
    #[serde(default = "twelve")]
    pub max_iter: usize,
    /// Converged when `max |P(y) − y|` relative to each state's size is below this (1e-9).
    #[serde(default = "tol")]
    pub tol: f64,
    /// Relative tolerance of the return-map runs (1e-11; atol = rtol * 1e-3).
    #[serde(default = "rtol")]
    pub rtol: f64,
    /// Relative difference step of the map's Jacobian (1e-6).
    #[serde(default = "fd_step")]
    pub fd_step: f64,
    /// Longest return to the section [s] (default: the run's length).
    pub max_period: Option<f64>,
}

fn last() -> i64 {
    -1
}
fn twelve() -> usize {
    12
}
fn tol() -> f64 {
    1e-9
}
fn rtol() -> f64 {
    1e-11
}
fn fd_step() -> f64 {
    1e-6
}

/// One multiplier.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
    /// Modulus.
    pub abs: f64,
}

/// The cycle found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitCycleResult {
    /// Period of the cycle [s].
    pub period_s: f64,
    /// The fixed point on the section: every state by name (the sectioned one at its level).
    pub state: Vec<(String, f64)>,
    /// Nontrivial characteristic multipliers, by decreasing modulus.
    pub multipliers: Vec<Multiplier>,
    /// Largest modulus.
    pub max_abs_multiplier: f64,
    /// `stable` (every |multiplier| < 1) or `unstable`.
    pub stability: &'static str,
    /// Whether Newton met `tol`.
    pub converged: bool,
    /// Scaled residual `max |P(y) − y| / s` at the end.
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Return-map runs.
    pub evaluations: usize,
    /// Time of the slip onset shooting started from [s].
    pub start_t: f64,
}

impl Analysis for LimitCycle {
    const NAME: &'static str = "limit_cycle";
    const DOC: &'static str =
        "limit cycle by shooting on the section v = velocity: period, fixed point, multipliers, stability";
    type Config = LimitCycleConfig;
    type Output = LimitCycleResult;

    fn prepare(cfg: &LimitCycleConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        let vi = velocity_index(sc, "a limit cycle")?;
        if !cfg.velocity.is_finite() {
            return Err(SpecError::at("velocity", format!("value {} is not finite", cfg.velocity)));
        }
        for (key, v, hi) in [("tol", cfg.tol, 1.0), ("rtol", cfg.rtol, 1e-3), ("fd_step", cfg.fd_step, 0.1)] {
            if !(v.is_finite() && v > 0.0 && v <= hi) {
                return Err(SpecError::at(key, format!("value {v} is out of range: allowed (0, {hi}]")));
            }
        }
        if cfg.max_iter == 0 || cfg.max_iter > 100 {
            return Err(SpecError::at(
                "max_iter",
                format!("value {} is out of range: allowed [1, 100]", cfg.max_iter),
            ));
        }
        if let Some(p) = cfg.max_period {
            positive("max_period", p)?;
        }
        if sc.spec.sampling.is_some() {
            return Err(SpecError::at(
                "",
                "needs continuous control: a sampled controller's clock phase is a state the section does not fix",
            ));
        }
        for (what, i) in [("input", &sc.spec.input), ("reference", &sc.spec.reference)] {
            if !matches!(i, InputSpec::Constant(_)) {
                return Err(SpecError::at(
                    "",
                    format!("needs an autonomous system: `{what}` must be constant (a return map of a driven system depends on the time)"),
                ));
            }
        }
        Ok(vec![Probe::level(vi, cfg.velocity)])
    }

    fn evaluate(cfg: &LimitCycleConfig, run: &BaseRun<'_>) -> Result<LimitCycleResult, String> {
        let sc = run.scenario;
        let vi = sc.velocity_index.ok_or("no velocity state")?;
        let onsets: Vec<_> = run.crossings[0].iter().filter(|c| c.up).collect();
        let k = if cfg.from_onset < 0 { onsets.len() as i64 + cfg.from_onset } else { cfg.from_onset };
        let start = usize::try_from(k).ok().and_then(|k| onsets.get(k)).ok_or_else(|| {
            format!("slip onset {} of {} in the run: none to start from", cfg.from_onset, onsets.len())
        })?;
        let spec = sc.spec.clone();
        let label = sc.label.clone();
        let make = move || {
            crate::scenario::build::build(&spec, label.clone()).map(|s| s.system).map_err(|e| e.to_string())
        };
        let options = crate::sim::Options {
            tol: Tolerance { rtol: cfg.rtol, atol: cfg.rtol * 1e-3 },
            ..sc.options.clone()
        };
        let pm = ReturnMap {
            make,
            index: vi,
            level: cfg.velocity,
            max_time: cfg.max_period.unwrap_or(sc.t_end - sc.t0),
            options,
            t0: start.t,
        };
        let mut y0 = start.x.clone();
        y0.remove(vi);
        let o = ShootingOptions { max_iter: cfg.max_iter, tol: cfg.tol, fd_step: cfg.fd_step };
        let c = shoot(&pm, &y0, o)?;
        let names = sc.system.state_names();
        let full = pm.full(&c.y);
        let multipliers: Vec<Multiplier> =
            c.multipliers.iter().map(|&(re, im)| Multiplier { re, im, abs: re.hypot(im) }).collect();
        let max_abs = multipliers.first().map_or(0.0, |m| m.abs);
        Ok(LimitCycleResult {
            period_s: c.period,
            state: names.into_iter().zip(full).collect(),
            multipliers,
            max_abs_multiplier: max_abs,
            stability: if max_abs < 1.0 { "stable" } else { "unstable" },
            converged: c.converged,
            residual: c.residual,
            iterations: c.iterations,
            evaluations: c.evaluations,
            start_t: start.t,
        })
    }
}
