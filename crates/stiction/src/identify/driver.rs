//! One model's fit from set-up to verdict: the starts, the growing horizon, the optimiser,
//! the map back from the inequalities' ratios, the statistics and the verdict.

use super::failures::Failures;
use super::free::{latin_hypercube, Free};
use super::lm;
use super::result::{ModelFit, Optimiser, ParamFit};
use super::setup::{prescribed_setup, simulation_setup, static_setup, Setup};
use super::spec::{Mode, ModelSpec};
use super::stats::{self, Goodness};
use super::Fit;
use crate::scenario::SpecError;

/// Fit one `[[model]]` in a single mode (the recipe's stages call this too).
pub(super) fn fit_model(
    fit: &Fit,
    m: &ModelSpec,
    at: &str,
    progress: &mut dyn FnMut(&lm::Progress),
) -> Result<ModelFit, SpecError> {
    let started = std::time::Instant::now();
    let s = match fit.file.fit.mode {
        Mode::Static => static_setup(fit, m, at)?,
        Mode::Prescribed => prescribed_setup(fit, m, at)?,
        Mode::Simulation => simulation_setup(fit, m, at, progress)?,
        // a sequence of the modes above (`Fit::run` sends it to `recipe::run`)
        Mode::LugreRecipe => {
            return Err(SpecError::at(at, "the LuGre recipe is run by `recipe::run`, stage by stage"))
        }
    };
    finish(fit, m, s, started, progress)
}

/// Optimise a set-up from its start (and the Latin-hypercube starts) and report.
pub(super) fn finish(
    fit: &Fit,
    m: &ModelSpec,
    s: Setup,
    started: std::time::Instant,
    progress: &mut dyn FnMut(&lm::Progress),
) -> Result<ModelFit, SpecError> {
    let f = &fit.file.fit;
    let central = f.jacobian == super::spec::Jacobian::Central;
    let frozen = f.jacobian == super::spec::Jacobian::Frozen && s.fit.replays();
    // the set-ups give the forward step sqrt(tol); the central one is tol^(1/3) = step^(2/3);
    // a frozen grid has no integration noise in its quotients, only truncation and round-off
    let fd_step = match (central, frozen) {
        (true, _) => s.fd_step.powf(2.0 / 3.0),
        (false, true) => lm::FROZEN_FD_STEP,
        (false, false) => s.fd_step,
    };
    let opts = lm::Options {
        max_iter: f.max_iter,
        fd_step,
        central,
        frozen,
        max_step: f.max_step,
        jumps: f.jumps,
        ..lm::Options::default()
    };
    // the optimiser works on the model's inequalities as ratios (identify::reparam)
    let rp = &s.reparam;
    let inner =
        Free { coords: rp.coords(&s.free.coords), start: rp.to_internal(&s.free.start), ..s.free.clone() };
    let problem = rp.wrap(s.fit.as_ref());
    let mut starts = vec![inner.start.clone()];
    let extra = m.multistart.unwrap_or(f.multistart).min(1000);
    if extra > 0 {
        starts.extend(latin_hypercube(&inner, extra, f.seed));
    }
    let (mut best, mut best_k, mut evaluations) = (None::<lm::Outcome>, 0, 0);
    let mut failed = Failures::default();
    let mut first_error = None;
    let seeds_of =
        |p0: &[f64], k: usize, ev: &mut usize, fl: &mut Failures, pr: &mut dyn FnMut(&lm::Progress)| {
            let ex = Explore { count: f.explore.min(1000), seed: f.seed.wrapping_add(k as u64) };
            seeds(&s, &problem, &inner, p0, ex, &opts, pr, ev, fl)
        };
    for (k, p0) in starts.iter().enumerate() {
        for (q0, from) in seeds_of(p0, k, &mut evaluations, &mut failed, progress) {
            let q =
                grow(&s, from, &problem, &inner.coords, &q0, &opts, progress, &mut evaluations, &mut failed);
            // where the whole window cannot be run from the horizon's end, from the start itself
            let run = lm::minimise(&problem, &inner.coords, &q, &opts, progress).or_else(|e| {
                if q == *p0 {
                    Err(e)
                } else {
                    lm::minimise(&problem, &inner.coords, p0, &opts, progress)
                }
            });
            match run {
                Ok(o) => {
                    evaluations += o.evaluations;
                    failed.merge(&o.failures);
                    if best.as_ref().is_none_or(|b| o.cost < b.cost) {
                        best = Some(o);
                        best_k = k;
                    }
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
    }
    // the optimiser's account of the best start (none: every start failed)
    let account = |o: Option<&lm::Outcome>| Optimiser {
        iterations: o.map_or(0, |o| o.iterations),
        evaluations,
        failed_evaluations: failed.count(),
        failures: failed.by_reason.clone(),
        jumps_tried: o.map_or(0, |o| o.jumps_tried),
        jumps_taken: o.map_or(0, |o| o.jumps_taken),
        stop: o.map_or("failed", |o| o.stop.name()),
        starts: starts.len(),
        best_start: best_k,
        cost: o.map_or(f64::NAN, |o| o.cost),
        wall_s: started.elapsed().as_secs_f64(),
    };
    let Some(mut o) = best else {
        // a numerical failure of this model, not bad input: reported, and the others go on
        let why = format!("no start could be evaluated: {}", first_error.unwrap_or_default());
        return Ok(failed_fit(m, s, why, account(None)));
    };
    o.p = rp.to_natural(&o.p);
    o.jacobian = rp.jacobian_to_natural(&o.jacobian, &o.p);
    let st = stats::statistics(&o.jacobian, &o.r, &o.p);
    let mut series = s.series;
    let label_err = |e: String| SpecError::at(format!("model `{}`", m.label), e);
    series.model = s.eval.predict(&o.p).map_err(label_err)?;
    series.measured = s.eval.measured().to_vec();
    let r: Vec<f64> = series.model.iter().zip(&series.measured).map(|(a, b)| a - b).collect();
    let w = series.fit.clone();
    let fit_g = Goodness::of(&r[w.clone()], &series.measured[w.clone()]);
    // segment means are no time series: no floor, no correlation
    let time_series = !(fit.file.fit.mode == Mode::Static && fit.file.fit.segments.is_some());
    let diagnostics = stats::Diagnostics::of(
        &series.t[w.clone()],
        &series.measured[w.clone()],
        &r[w],
        time_series,
        o.stop.name(),
    );
    let verdict = stats::verdict(&s.free.paths, &o.p, &st, &o.at_bound, &o.unevaluated, diagnostics);
    let validation = series.validation.clone().map(|w| Goodness::of(&r[w.clone()], &series.measured[w]));
    let parameters = ParamFit::list(&s.free, &o, &st);
    Ok(ModelFit {
        label: m.label.clone(),
        model: s.model,
        status: verdict.status,
        parameters,
        statistics: st,
        verdict,
        fit: fit_g,
        validation,
        optimiser: account(Some(&o)),
        fitted: (s.fitted)(&o.p).map_err(label_err)?,
        stages: s.stages,
        notes: s.notes,
        series,
    })
}

/// The growing horizon from `p0`: each prefix of the fit window is fitted from where the
/// shorter one ended, and its optimum is taken only where it also lowers the cost of the next
/// longer window (the whole one after the last): a short window leaves parameters it does not
/// see free to wander, and such a wander is refused. Returns the start for the whole window.
#[allow(clippy::too_many_arguments)]
fn grow(
    s: &Setup,
    from: usize,
    whole: &dyn lm::Problem,
    coords: &[lm::Coordinate],
    p0: &[f64],
    opts: &lm::Options,
    progress: &mut dyn FnMut(&lm::Progress),
    evaluations: &mut usize,
    failed: &mut Failures,
) -> Vec<f64> {
    let rp = &s.reparam;
    let mut q = p0.to_vec();
    for (k, h) in s.horizons.iter().enumerate().skip(from) {
        let Ok(o) = lm::minimise(&rp.wrap(h.as_ref()), coords, &q, opts, progress) else { continue };
        *evaluations += o.evaluations + 2;
        failed.merge(&o.failures);
        let next_cost = |x: &[f64]| match s.horizons.get(k + 1) {
            Some(n) => cost(&rp.wrap(n.as_ref()), x),
            None => cost(whole, x),
        };
        if next_cost(&o.p) < next_cost(&q) {
            q = o.p;
        }
    }
    q
}

/// `½`-free sum of squares of `p`'s residuals at `q` (infinite where it cannot be evaluated).
fn cost(p: &dyn lm::Problem, q: &[f64]) -> f64 {
    p.residuals(q).map_or(f64::INFINITY, |r| r.iter().map(|x| x * x).sum::<f64>())
}

/// How many candidates to explore around a start, and their seed.
#[derive(Debug, Clone, Copy)]
struct Explore {
    count: usize,
    seed: u64,
}

/// Candidates explored within a factor 3 of the start carried on: the given start and
/// `ex.count` Latin-hypercube points around it (log coordinates: `[p/3, 3p]`; linear ones:
/// `p ± 2|p|`; inside the bounds), each fitted on the shortest horizon (at most 30
/// iterations), ranked by their cost on the next horizon; the best two go on from horizon 1.
/// Without horizons or exploration: the start itself, from horizon 0.
#[allow(clippy::too_many_arguments)]
fn seeds(
    s: &Setup,
    whole: &dyn lm::Problem,
    inner: &Free,
    p0: &[f64],
    ex: Explore,
    opts: &lm::Options,
    progress: &mut dyn FnMut(&lm::Progress),
    evaluations: &mut usize,
    failed: &mut Failures,
) -> Vec<(Vec<f64>, usize)> {
    let Some(first) = s.horizons.first() else { return vec![(p0.to_vec(), 0)] };
    if ex.count == 0 {
        return vec![(p0.to_vec(), 0)];
    }
    let around = Free {
        coords: inner
            .coords
            .iter()
            .zip(p0)
            .map(|(c, &p)| {
                let (lo, hi) =
                    if c.log { (p / 3.0, p * 3.0) } else { (p - 2.0 * p.abs(), p + 2.0 * p.abs()) };
                lm::Coordinate { lo: lo.max(c.lo), hi: hi.min(c.hi), log: c.log }
            })
            .collect(),
        start: p0.to_vec(),
        ..inner.clone()
    };
    let rp = &s.reparam;
    let short = rp.wrap(first.as_ref());
    let second = s.horizons.get(1).map(|n| rp.wrap(n.as_ref()));
    let next: &dyn lm::Problem = match &second {
        Some(n) => n,
        None => whole,
    };
    let quick = lm::Options { max_iter: opts.max_iter.min(30), ..opts.clone() };
    let mut ranked: Vec<(f64, Vec<f64>)> = std::iter::once(p0.to_vec())
        .chain(latin_hypercube(&around, ex.count, ex.seed))
        .filter_map(|c| {
            let o = lm::minimise(&short, &inner.coords, &c, &quick, progress).ok()?;
            *evaluations += o.evaluations + 1;
            failed.merge(&o.failures);
            Some((cost(next, &o.p), o.p))
        })
        .collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(Vec<f64>, usize)> = ranked.into_iter().take(2).map(|(_, p)| (p, 1)).collect();
    if out.is_empty() {
        out.push((p0.to_vec(), 0));
    }
    out
}

/// The report of a model that could not be fitted at all: the start values, no statistics,
/// status `failed` (code 4) with the reason.
fn failed_fit(m: &ModelSpec, s: Setup, why: String, optimiser: Optimiser) -> ModelFit {
    let k = s.free.paths.len();
    let nan = vec![f64::NAN; k];
    let statistics = stats::Statistics {
        se: nan.clone(),
        ci95: vec![[f64::NAN; 2]; k],
        correlation: Vec::new(),
        condition: f64::NAN,
        dof: 0,
        sigma: f64::NAN,
        se_hac: nan,
        ci95_hac: vec![[f64::NAN; 2]; k],
        hac_lags: 0,
    };
    let parameters = (0..k)
        .map(|i| ParamFit {
            path: s.free.paths[i].clone(),
            unit: s.free.units[i],
            start: s.free.start[i],
            value: s.free.start[i],
            se: f64::NAN,
            ci95: [f64::NAN; 2],
            se_hac: f64::NAN,
            ci95_hac: [f64::NAN; 2],
            at_bound: false,
        })
        .collect();
    let mut series = s.series;
    series.measured = s.eval.measured().to_vec();
    series.model = vec![f64::NAN; series.measured.len()];
    let none = Goodness { n: series.fit.len(), rms: f64::NAN, r2: f64::NAN, nrmse: f64::NAN };
    let verdict = stats::Verdict {
        status: "failed",
        code: 4,
        diagnostics: stats::Diagnostics {
            rms: f64::NAN,
            range: f64::NAN,
            noise_floor: None,
            residual_over_floor: None,
            whiteness: None,
            stop: "failed",
        },
        undetermined: Vec::new(),
        correlated: Vec::new(),
        at_bound: Vec::new(),
        words: vec![format!("failed: {why}; nothing was fitted")],
    };
    ModelFit {
        label: m.label.clone(),
        model: s.model,
        status: verdict.status,
        parameters,
        statistics,
        verdict,
        fit: none,
        validation: None,
        optimiser,
        fitted: toml::Table::new(),
        stages: s.stages,
        notes: s.notes,
        series,
    }
}
