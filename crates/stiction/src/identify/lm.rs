//! Bounded Levenberg–Marquardt over a residual vector.
//!
//! Our own rather than a crate: `levenberg-marquardt` (nalgebra) has no bounds, `argmin`'s
//! least-squares solvers (Gauss–Newton) have neither bounds nor damping; identification
//! needs all of these at once: box bounds with an active set, log coordinates for parameters
//! that span decades, a trial point whose simulation fails counted as a rejected step (never
//! an abort), and finite-difference Jacobian columns evaluated in parallel (rayon). The
//! linear algebra is nalgebra's (Cholesky of the damped normal equations).
//!
//! Algorithm: parameters `p` are mapped to internal coordinates `q` (`q = ln p` for log
//! parameters, else `q = p`); each iteration solves `(JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr` over the
//! free coordinates (a coordinate at a bound whose gradient pushes outwards is held), clips
//! the trial point into the bounds and accepts it when the gain ratio
//! `ρ = (C − C_trial)/(predicted decrease) > 1e-4`; λ follows Nielsen's update. A straight
//! stretch of accepted steps is followed by a jump along it, kept only where one damped step
//! from the jump point lowers the cost ([`Options::jumps`], `identify::jump`).
//!
//! Simulated residuals ([`Problem::replays`]) with [`Options::frozen`]: the Jacobian's
//! difference quotients, its base point and the trial points are all simulated on the step
//! grid of the current point's adaptive run ([`StepGrid`]), so every cost the gain ratio
//! compares belongs to one smooth discrete model — near the optimum two adaptive runs differ
//! by integration noise as large as a step's decrease. An accepted trial keeps the grid for
//! a few points in a row (its replay is then the next Jacobian's base, `KEEP_GRID`); after
//! those, or where the trial needed an adaptive run, the accepted point is run adaptively for
//! its own grid. The reported residuals at the optimum are an adaptive run's.

use super::damped::Normal;
use super::differences::Differences;
use super::failures::Failures;
use super::jump::Jumps;
use crate::sim::StepGrid;
use nalgebra::DMatrix;
use std::sync::Arc;

pub(super) use super::problem::{natural, residuals_on};
pub use super::problem::{Coordinate, Gridded, Options, Problem, FROZEN_FD_STEP};

/// Progress of one iteration, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Iteration number (from 1).
    pub iteration: usize,
    /// Cost `½ Σ r²` after the iteration.
    pub cost: f64,
    /// Norm of the accepted step in internal coordinates (0 if rejected).
    pub step: f64,
    /// Damping λ.
    pub lambda: f64,
}

/// The result of one optimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Parameters at the optimum (natural units).
    pub p: Vec<f64>,
    /// Residuals there.
    pub r: Vec<f64>,
    /// Cost `½ Σ r²`.
    pub cost: f64,
    /// Jacobian `∂r/∂p` in natural units at the optimum (row-major `len × n`).
    pub jacobian: DMatrix<f64>,
    /// Iterations taken.
    pub iterations: usize,
    /// Residual evaluations (Jacobian columns included).
    pub evaluations: usize,
    /// Trial points whose evaluation failed (penalised, rejected), by reason.
    pub failures: Failures,
    /// Jumps along the path tried ([`Options::jumps`]; each costs `k + 3` runs besides the
    /// iterations': the jump point's run, its Jacobian with the base replay, the trial).
    pub jumps_tried: usize,
    /// Jumps taken (their point's cost was below the current one).
    pub jumps_taken: usize,
    /// Why it stopped.
    pub stop: Stop,
    /// Parameters that end on a bound.
    pub at_bound: Vec<bool>,
    /// Parameters whose Jacobian column at the optimum could not be evaluated (the model
    /// failed on both sides): their column is zero and their statistics unknown.
    pub unevaluated: Vec<bool>,
}

/// Why [`minimise`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// `max_iter` iterations were taken (not converged).
    MaxIter,
    /// The damped normal equations' gradient vanished on the free coordinates: stationary.
    Gradient,
    /// The step shrank below `xtol` relative to the point.
    Step,
    /// An accepted step lowered the cost by less than `ftol` relative.
    Cost,
    /// No step lowered the cost, λ raised 40 times.
    NoDecrease,
}

impl Stop {
    /// The name in reports and the JSON (`max_iter`, `gradient`, `step`, `cost`,
    /// `no_decrease`).
    pub fn name(self) -> &'static str {
        match self {
            Stop::MaxIter => "max_iter",
            Stop::Gradient => "gradient",
            Stop::Step => "step",
            Stop::Cost => "cost",
            Stop::NoDecrease => "no_decrease",
        }
    }
}

fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

/// Minimise `½ Σ r(p)²` from `p0` within the coordinates' bounds.
pub fn minimise(
    problem: &dyn Problem,
    coords: &[Coordinate],
    p0: &[f64],
    opts: &Options,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Outcome, String> {
    let bounds: Vec<(f64, f64)> = coords.iter().map(Coordinate::q_bounds).collect();
    let clip = |q: &mut [f64]| {
        for (qi, (lo, hi)) in q.iter_mut().zip(&bounds) {
            *qi = qi.clamp(*lo, *hi);
        }
    };
    let to_p = |q: &[f64]| natural(q, coords);
    let mut q: Vec<f64> = p0.iter().zip(coords).map(|(p, c)| c.to_q(*p)).collect();
    clip(&mut q);
    // the size of a linear coordinate, for its difference step and step bound: its start
    // value, or its bounded range where it starts at zero, or 1
    let scale: Vec<f64> = q
        .iter()
        .zip(coords)
        .map(|(q, c)| match (c.log, *q != 0.0, (c.hi - c.lo).is_finite()) {
            (true, _, _) => 1.0,
            (false, true, _) => q.abs(),
            (false, false, true) => c.hi - c.lo,
            _ => 1.0,
        })
        .collect();
    let step_bound =
        |i: usize, q: &[f64]| opts.max_step * if coords[i].log { 1.0 } else { q[i].abs().max(scale[i]) };
    let mut evaluations = 1;
    let mut failures = Failures::default();
    let frozen = opts.frozen && problem.replays();
    // an adaptive evaluation: its residuals and (frozen) its step grid
    let evaluate = |q: &[f64]| -> Result<Point, String> {
        if frozen {
            residuals_on(problem, &to_p(q), &StepGrid::Record).map(|g| Point {
                r: g.y,
                grid: Some(g.steps.into()),
                on_grid: false,
            })
        } else {
            problem.residuals(&to_p(q)).map(|r| Point { r, grid: None, on_grid: false })
        }
    };
    let mut cur = evaluate(&q).map_err(|e| format!("the start point cannot be evaluated: {e}"))?;
    let mut c = cost(&cur.r);
    let (mut lambda, mut nu) = (1e-3, 2.0);
    let mut stop = Stop::MaxIter;
    let mut iterations = 0;
    let jac_at = |q: &[f64], cur: &Point, evaluations: &mut usize| {
        let d = Differences { problem, coords, bounds: &bounds, scale: &scale, opts };
        d.jacobian(q, &cur.r, cur.grid.as_ref(), cur.on_grid, evaluations)
    };
    // residuals replayed on `grid` where it suits the point: no more than one replayed step in
    // REPLAY_OVER_TOLERANCE_SHARE far beyond the tolerance (else a stick or slip moved across it)
    let replay_on = |grid: Option<&Arc<[f64]>>, q: &[f64]| {
        grid.and_then(|g| {
            residuals_on(problem, &to_p(q), &StepGrid::Replay(g.clone()))
                .ok()
                .filter(|run| run.over_tolerance as usize * REPLAY_OVER_TOLERANCE_SHARE <= g.len())
                .map(|run| run.y)
        })
    };
    // a jump's attempt (`identify::jump`): the jump point's own run and Jacobian, one damped
    // step with the current λ and its trial (on that run's grid where it suits, as a step's
    // trial is); the trial's coordinates, point and cost, where all of them could be evaluated
    let jump_from = |qe: &[f64], lambda: f64, evaluations: &mut usize| -> Option<(Vec<f64>, Point, f64)> {
        *evaluations += 1;
        let pe = evaluate(qe).ok()?;
        let (je, _, re) = jac_at(qe, &pe, evaluations);
        let (qt, _) = Normal::new(&je, &re, qe, &bounds).step(qe, lambda, &bounds, |i| step_bound(i, qe))?;
        *evaluations += 1;
        let pt = match replay_on(pe.grid.as_ref(), &qt) {
            Some(r) => Point { r, grid: pe.grid.clone(), on_grid: true },
            None => evaluate(&qt).ok()?,
        };
        let ct = cost(&pt.r);
        Some((qt, pt, ct))
    };
    let mut jumps = Jumps::new(&q, c);
    // `r_lin`: the residuals the Jacobian belongs to (on the grid, where frozen)
    let (mut jac, mut unevaluated, mut r_lin) = jac_at(&q, &cur, &mut evaluations);
    // accepted points since the grid was last recorded (see `KEEP_GRID`)
    let mut kept = 0;
    for it in 1..=opts.max_iter {
        iterations = it;
        let normal = Normal::new(&jac, &r_lin, &q, &bounds);
        let c_lin = cost(&r_lin);
        if normal.stationary() {
            stop = Stop::Gradient;
            break;
        }
        let mut accepted = false;
        let mut step_norm = 0.0;
        // inner loop: raise λ until a step is accepted (or the step vanishes)
        for _ in 0..40 {
            let Some((qt, d)) = normal.step(&q, lambda, &bounds, |i| step_bound(i, &q)) else {
                lambda *= nu;
                nu *= 2.0;
                continue;
            };
            step_norm = d.norm();
            let qn = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if step_norm <= opts.xtol * (qn + opts.xtol) {
                stop = Stop::Step;
                break;
            }
            let predicted = normal.predicted(&d);
            evaluations += 1;
            // the trial on the current grid, consistent with the Jacobian and `r_lin` (two
            // adaptive runs' costs differ by integration noise that near the optimum is as
            // large as one step's decrease), unless that grid does not suit it (more than one
            // replayed step in REPLAY_OVER_TOLERANCE_SHARE far beyond the tolerance: a stick
            // or slip that moved across it); then adaptive, against the current point's
            // adaptive cost. An accepted trial is run adaptively for its residuals and grid.
            let trial = match replay_on(cur.grid.as_ref(), &qt) {
                Some(rt) => Ok((cost(&rt), c_lin, Trial::Grid(rt))),
                None => evaluate(&qt).map(|pt| (cost(&pt.r), c, Trial::Run(pt))),
            };
            match trial {
                Ok((ct, c_ref, tr)) => {
                    let rho = if predicted > 0.0 { (c_ref - ct) / predicted } else { -1.0 };
                    if ct.is_finite() && rho > 1e-4 {
                        let point = match tr {
                            // a replayed trial (its grid suited it) keeps the grid for a
                            // few points (`KEEP_GRID`)
                            Trial::Grid(r) if kept + 1 < KEEP_GRID => {
                                kept += 1;
                                Point { r, grid: cur.grid.clone(), on_grid: true }
                            }
                            // else it is run adaptively for its residuals and grid
                            Trial::Grid(_) => {
                                kept = 0;
                                evaluations += 1;
                                match evaluate(&qt) {
                                    Ok(pt) => pt,
                                    Err(e) => {
                                        failures.record(&e);
                                        lambda *= nu;
                                        nu *= 2.0;
                                        continue;
                                    }
                                }
                            }
                            Trial::Run(pt) => {
                                kept = 0;
                                pt
                            }
                        };
                        let rel = (c_ref - ct) / c_ref.max(f64::MIN_POSITIVE);
                        q = qt;
                        c = cost(&point.r);
                        cur = point;
                        lambda *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                        nu = 2.0;
                        accepted = true;
                        if rel < opts.ftol {
                            stop = Stop::Cost;
                        }
                        break;
                    }
                }
                Err(e) => failures.record(&e),
            }
            lambda *= nu;
            nu *= 2.0;
        }
        progress(&Progress { iteration: it, cost: c, step: if accepted { step_norm } else { 0.0 }, lambda });
        if !accepted {
            if stop == Stop::MaxIter {
                stop = Stop::NoDecrease;
            }
            break;
        }
        // a jump from the accepted point, before its Jacobian (a taken jump needs none there)
        if opts.jumps && stop == Stop::MaxIter {
            jumps.record(&q, c);
            if let Some(qe) = jumps.propose(&bounds, |i| step_bound(i, &q)) {
                let taken = match jump_from(&qe, lambda, &mut evaluations) {
                    Some((qt, pt, ct)) if ct < c => {
                        kept = usize::from(pt.on_grid);
                        (q, c, cur) = (qt, ct, pt);
                        true
                    }
                    _ => false,
                };
                jumps.outcome(taken, &q, c);
            }
        }
        // q moved: the Jacobian there (for the next step, or for the statistics at the end);
        // a rejected or empty step leaves it current
        (jac, unevaluated, r_lin) = jac_at(&q, &cur, &mut evaluations);
        if stop != Stop::MaxIter {
            break;
        }
    }
    // the reported residuals are an adaptive run's at the optimum, not a kept grid's replay
    if cur.on_grid {
        evaluations += 1;
        if let Ok(pt) = evaluate(&q) {
            c = cost(&pt.r);
            cur = pt;
        }
    }
    let p = to_p(&q);
    // natural-unit Jacobian: ∂r/∂p = ∂r/∂q · dq/dp
    let mut jn = jac;
    for (i, cd) in coords.iter().enumerate() {
        if cd.log {
            let f = 1.0 / p[i];
            jn.column_mut(i).scale_mut(f);
        }
    }
    let at_bound = q.iter().zip(&bounds).map(|(q, (lo, hi))| q <= lo || q >= hi).collect();
    Ok(Outcome {
        p,
        r: cur.r,
        cost: c,
        jacobian: jn,
        iterations,
        evaluations,
        failures,
        jumps_tried: jumps.tried,
        jumps_taken: jumps.taken,
        stop,
        at_bound,
        unevaluated,
    })
}

/// How a trial was evaluated: replayed on the current grid (its residuals), or run
/// adaptively.
enum Trial {
    Grid(Vec<f64>),
    Run(Point),
}

/// An accepted trial replayed on the current grid (which suited it: see
/// `REPLAY_OVER_TOLERANCE_SHARE`) becomes the next point on that grid — its replay is the
/// base of the next Jacobian — for up to this many points in a row; then (or after an
/// adaptive trial) the accepted point is run adaptively for a fresh grid. Each kept point
/// saves two of an iteration's `k + 3` runs (the adaptive run and the base replay). On the
/// benchmark of docs/identification.md: 7.3 instead of 9.0 runs per iteration, the same
/// iterations and fitted values to 2 digits of their errors; never refreshing moved them.
const KEEP_GRID: usize = 8;

/// A trial replayed on the current grid is trusted unless more than one step in this many
/// exceeds the tolerance far (see `sim::StepGrid`): a stick or slip instant that moved by a
/// step or two puts a few steps there, none of them wrong by more than a few tolerances.
const REPLAY_OVER_TOLERANCE_SHARE: usize = 100;

/// A point the optimiser stands on: its residuals and (frozen) its step grid; `on_grid`:
/// the residuals are a replay of that grid (a kept grid), not the run that recorded it.
struct Point {
    r: Vec<f64>,
    grid: Option<Arc<[f64]>>,
    on_grid: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Exp {
        t: Vec<f64>,
        y: Vec<f64>,
    }
    impl Problem for Exp {
        fn measured(&self) -> &[f64] {
            &self.y
        }
        fn predict(&self, p: &[f64]) -> Result<Vec<f64>, String> {
            Ok(self.t.iter().map(|t| p[0] * (-p[1] * t).exp() + p[2]).collect())
        }
    }

    /// The exponential as a "simulation" that records and replays a grid: an adaptive run
    /// (`Record`) is off by `bias` (its integration error), a replay exact; counts the runs.
    struct Gridded3 {
        inner: Exp,
        bias: f64,
        records: std::sync::atomic::AtomicUsize,
        replays: std::sync::atomic::AtomicUsize,
    }
    impl Problem for Gridded3 {
        fn measured(&self) -> &[f64] {
            &self.inner.y
        }
        fn predict(&self, p: &[f64]) -> Result<Vec<f64>, String> {
            self.inner.predict(p)
        }
        fn replays(&self) -> bool {
            true
        }
        fn predict_grid(&self, p: &[f64], grid: &StepGrid) -> Result<Gridded, String> {
            use std::sync::atomic::Ordering::Relaxed;
            let mut y = self.inner.predict(p)?;
            let steps = match grid {
                StepGrid::Replay(_) => {
                    self.replays.fetch_add(1, Relaxed);
                    Vec::new()
                }
                _ => {
                    self.records.fetch_add(1, Relaxed);
                    y.iter_mut().for_each(|v| *v += self.bias);
                    vec![1.0, 2.0]
                }
            };
            Ok(Gridded { y, steps, over_tolerance: 0 })
        }
    }

    #[test]
    fn a_kept_grid_saves_runs_and_the_optimum_reports_an_adaptive_run() {
        use std::sync::atomic::Ordering::Relaxed;
        let t: Vec<f64> = (0..50).map(|k| k as f64 * 0.1).collect();
        let y = t.iter().map(|t| 2.0 * (-1.3 * t).exp() + 0.5).collect();
        let prob = Gridded3 { inner: Exp { t, y }, bias: 1e-9, records: 0.into(), replays: 0.into() };
        let free = Coordinate { lo: f64::NEG_INFINITY, hi: f64::INFINITY, log: false };
        let coords = [free.clone(), Coordinate { lo: 0.0, hi: f64::INFINITY, log: true }, free];
        // a small step bound: many short accepted steps (ln(5/1.3)/0.05 ≈ 27 at least)
        let opts = Options { frozen: true, max_step: 0.05, jumps: false, ..Options::default() };
        let o = minimise(&prob, &coords, &[1.0, 5.0, 0.0], &opts, &mut |_| {}).unwrap();
        for (p, want) in o.p.iter().zip([2.0, 1.3, 0.5]) {
            assert!((p - want).abs() < 1e-6, "{:?}", o.p);
        }
        let (records, replays) = (prob.records.load(Relaxed), prob.replays.load(Relaxed));
        assert!(o.iterations >= 16, "{} iterations: too few to see the grid kept", o.iterations);
        // one adaptive run per KEEP_GRID accepted points (plus the start and the final one),
        // not one per point: fewer than one in four
        assert!(
            records <= o.iterations / KEEP_GRID + 3,
            "{records} adaptive runs in {} iterations",
            o.iterations
        );
        assert!(records * 4 <= o.iterations + 8, "{records} adaptive runs in {} iterations", o.iterations);
        // per iteration: k columns and a trial on the grid, a base replay only after a new grid
        assert!(replays <= o.iterations * 4 + records, "{replays} replays");
        // the reported residuals are an adaptive run's (they carry its bias)
        let exact = prob.inner.predict(&o.p).unwrap();
        let r_exact: Vec<f64> = exact.iter().zip(&prob.inner.y).map(|(m, y)| m - y).collect();
        let shift = o.r.iter().zip(&r_exact).map(|(a, b)| a - b).sum::<f64>() / o.r.len() as f64;
        assert!((shift - 1e-9).abs() < 1e-12, "mean difference from the exact residuals {shift:e}");
    }

    #[test]
    fn recovers_an_exponential_and_respects_bounds() {
        let t: Vec<f64> = (0..50).map(|k| k as f64 * 0.1).collect();
        let y = t.iter().map(|t| 2.0 * (-1.3 * t).exp() + 0.5).collect();
        let prob = Exp { t, y };
        let free = Coordinate { lo: f64::NEG_INFINITY, hi: f64::INFINITY, log: false };
        let pos = Coordinate { lo: 0.0, hi: f64::INFINITY, log: true };
        let coords = [free.clone(), pos, free.clone()];
        let o = minimise(&prob, &coords, &[1.0, 5.0, 0.0], &Options::default(), &mut |_| {}).unwrap();
        for (p, want) in o.p.iter().zip([2.0, 1.3, 0.5]) {
            assert!((p - want).abs() < 1e-7, "{:?}", o.p);
        }
        // an upper bound below the truth holds the parameter on it
        let capped = [free.clone(), Coordinate { lo: 0.0, hi: 1.0, log: true }, free];
        let o = minimise(&prob, &capped, &[1.0, 0.5, 0.0], &Options::default(), &mut |_| {}).unwrap();
        assert!((o.p[1] - 1.0).abs() < 1e-12 && o.at_bound[1] && !o.at_bound[0], "{:?}", o.p);
    }
}
