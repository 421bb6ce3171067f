//! `[analysis.limit_cycle]`: a limit cycle (stick-slip, hunting) located by shooting on the
//! Poincaré section `v = velocity` (upward: slip onset), with its period and characteristic
//! multipliers ([`crate::analysis::shooting`]: Newton on the return map, multipliers from a
//! finite-difference Jacobian of the map in section coordinates).
//!
//! The start is the state at a slip onset of the base run (`from_onset`, default the last
//! one), so a run that only approaches the cycle is enough; the return-map runs use the
//! run's solver at the tolerance `rtol` (tighter than the difference step `fd_step`). The
//! system must be autonomous: constant input and reference, and continuous control — or, for
//! a sampled P/PD loop (`[sampling]`, no delay, no encoder: no discrete state besides the
//! plant's), the stroboscopic section instead: `samples` sample periods from the base run's
//! final state (its end a whole number of samples after the start, so the clock's phase is
//! the start's), [`crate::analysis::shooting::Stroboscopic`].

use super::{positive, velocity_index, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::analysis::shooting::{shoot, Cycle, ReturnMap, ShootingOptions, Stroboscopic};
use crate::scenario::control_spec::ControllerSpec;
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
    /// The section: the velocity crosses this level upwards [m/s] (continuous control).
    pub velocity: Option<f64>,
    /// The stroboscopic section of a sampled loop: the cycle's length in sample periods.
    pub samples: Option<usize>,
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
    /// Time of the slip onset (or, stroboscopic, of the run's end) shooting started from [s].
    pub start_t: f64,
    /// `velocity` (the crossing section) or `stroboscopic`.
    pub section: &'static str,
}

impl Analysis for LimitCycle {
    const NAME: &'static str = "limit_cycle";
    const DOC: &'static str =
        "limit cycle by shooting on the section v = velocity (or every `samples` samples of a sampled loop): period, fixed point, multipliers, stability";
    type Config = LimitCycleConfig;
    type Output = LimitCycleResult;

    fn prepare(cfg: &LimitCycleConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        let vi = velocity_index(sc, "a limit cycle")?;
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
        for (what, i) in [("input", &sc.spec.input), ("reference", &sc.spec.reference)] {
            if !matches!(i, InputSpec::Constant(_)) {
                return Err(SpecError::at(
                    "",
                    format!("needs an autonomous system: `{what}` must be constant (a return map of a driven system depends on the time)"),
                ));
            }
        }
        if let Some(s) = &sc.spec.sampling {
            stroboscopic_ok(cfg, sc, s)?;
            return Ok(Vec::new());
        }
        if cfg.samples.is_some() {
            return Err(SpecError::at(
                "samples",
                "the stroboscopic section needs a sampled loop ([sampling])",
            ));
        }
        let velocity = cfg.velocity.ok_or_else(|| {
            SpecError::at("velocity", "missing: the section's velocity level [m/s] (e.g. 1e-6, slip onset)")
        })?;
        if !velocity.is_finite() {
            return Err(SpecError::at("velocity", format!("value {velocity} is not finite")));
        }
        Ok(vec![Probe::level(vi, velocity)])
    }

    fn evaluate(cfg: &LimitCycleConfig, run: &BaseRun<'_>) -> Result<LimitCycleResult, String> {
        let sc = run.scenario;
        if let Some(s) = &sc.spec.sampling {
            return stroboscopic(cfg, run, s.ts);
        }
        let vi = sc.velocity_index.ok_or("no velocity state")?;
        let onsets: Vec<_> = run.crossings[0].iter().filter(|c| c.up).collect();
        let k = if cfg.from_onset < 0 { onsets.len() as i64 + cfg.from_onset } else { cfg.from_onset };
        let start = usize::try_from(k).ok().and_then(|k| onsets.get(k)).ok_or_else(|| {
            format!("slip onset {} of {} in the run: none to start from", cfg.from_onset, onsets.len())
        })?;
        let pm = ReturnMap {
            make: sc.system_maker(),
            index: vi,
            level: cfg.velocity.unwrap_or_default(),
            max_time: cfg.max_period.unwrap_or(sc.t_end - sc.t0),
            options: options(cfg, sc),
            t0: start.t,
        };
        let mut y0 = start.x.clone();
        y0.remove(vi);
        let o = ShootingOptions { max_iter: cfg.max_iter, tol: cfg.tol, fd_step: cfg.fd_step };
        let c = shoot(&pm, &y0, o)?;
        Ok(result(sc, pm.full(&c.y), &c, start.t, "velocity"))
    }
}

/// The checks of the stroboscopic section: a sampled P/PD loop without a discrete state of
/// its own, and a run that ends on a sample instant.
fn stroboscopic_ok(
    cfg: &LimitCycleConfig,
    sc: &Scenario,
    s: &crate::scenario::control_spec::SamplingSpec,
) -> Result<(), SpecError> {
    let n = cfg.samples.ok_or_else(|| {
        SpecError::at(
            "samples",
            "missing: a sampled loop is shot on the stroboscopic section of `samples` sample periods",
        )
    })?;
    if n == 0 || n > 1_000_000 {
        return Err(SpecError::at("samples", format!("value {n} is out of range: allowed [1, 1000000]")));
    }
    if cfg.velocity.is_some() {
        return Err(SpecError::at("velocity", "a sampled loop has no crossing section: give `samples` only"));
    }
    let plain = matches!(&sc.spec.controller, Some(ControllerSpec::Pid(p)) if p.ki == 0.0 && p.tf == 0.0);
    if !plain || s.delay != 0 || s.counts_per_unit.is_some() {
        return Err(SpecError::at(
            "",
            "the stroboscopic section needs a sampled P/PD loop (ki = 0, tf = 0), delay 0 and no encoder: \
             any other discrete state (integral, pending force, last count) is not in the section",
        ));
    }
    let k = (sc.t_end - sc.t0) / s.ts;
    if (k - k.round()).abs() > 1e-9 * k.max(1.0) {
        return Err(SpecError::at(
            "",
            format!(
                "the run must end on a sample instant: t_end - t0 = {k} sample periods, not a whole number"
            ),
        ));
    }
    Ok(())
}

/// Shooting on the stroboscopic section from the base run's final state.
fn stroboscopic(cfg: &LimitCycleConfig, run: &BaseRun<'_>, ts: f64) -> Result<LimitCycleResult, String> {
    let sc = run.scenario;
    let n = cfg.samples.ok_or("no samples")?;
    let pm =
        Stroboscopic { make: sc.system_maker(), period: n as f64 * ts, options: options(cfg, sc), t0: sc.t0 };
    let o = ShootingOptions { max_iter: cfg.max_iter, tol: cfg.tol, fd_step: cfg.fd_step };
    let c = shoot(&pm, &run.report.x, o)?;
    Ok(result(sc, c.y.clone(), &c, sc.t_end, "stroboscopic"))
}

/// The run's solver options at the map's tolerance.
fn options(cfg: &LimitCycleConfig, sc: &Scenario) -> crate::sim::Options {
    crate::sim::Options { tol: Tolerance { rtol: cfg.rtol, atol: cfg.rtol * 1e-3 }, ..sc.options.clone() }
}

fn result(sc: &Scenario, full: Vec<f64>, c: &Cycle, start_t: f64, section: &'static str) -> LimitCycleResult {
    let names = sc.system.state_names();
    let multipliers: Vec<Multiplier> =
        c.multipliers.iter().map(|&(re, im)| Multiplier { re, im, abs: re.hypot(im) }).collect();
    let max_abs = multipliers.first().map_or(0.0, |m| m.abs);
    LimitCycleResult {
        period_s: c.period,
        state: names.into_iter().zip(full).collect(),
        multipliers,
        max_abs_multiplier: max_abs,
        stability: if max_abs < 1.0 { "stable" } else { "unstable" },
        converged: c.converged,
        residual: c.residual,
        iterations: c.iterations,
        evaluations: c.evaluations,
        start_t,
        section,
    }
}
