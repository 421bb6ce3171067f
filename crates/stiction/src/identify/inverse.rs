//! The inverse-dynamics (equation-error) stage before a simulation fit.
//!
//! An output-error fit of a drive with dry friction has plateaus: from a start whose static
//! friction exceeds the largest applied force the simulated mass never slides, the position
//! barely depends on the friction parameters, and no gradient points the way out (scipy's
//! `least_squares` runs `Fs` off to 3.7e5 N on the benchmark from such a start). The plant's
//! force balance gives the friction force without simulating: with `v` and `a` from the
//! measured position by a local polynomial, the velocity row `v̇ = α(t, x, v) − β F` of an
//! open-loop plant yields `F̂ = (α − a)/β`. The friction parameters are first fitted to `F̂`
//! by prescribed motion (no plateau: the motion is given) and the simulation fit starts there.

use super::data::Dataset;
use super::differentiate::{derivatives, two_window};
use super::free::{friction_rows, resolve, Free};
use super::lm;
use super::prescribed::PrescribedProblem;
use super::result::{ParamFit, Stage};
use super::spec::{InverseSpec, ModelSpec};
use super::stats::{self, Goodness};
use crate::experiment::Experiment;
use crate::scenario::SpecError;
use std::sync::Arc;

/// Fit the free friction parameters of `e` to the inverse-dynamics force estimate on the
/// fitting window and move `free`'s start values there (`opts`: whether frozen and with
/// jumps; the iterations and difference step are this stage's own).
pub(super) fn start(
    data: &Dataset,
    e: &Experiment,
    free: &mut Free,
    spec: InverseSpec,
    rtol: f64,
    opts: lm::Options,
    progress: &mut dyn FnMut(&lm::Progress),
) -> Result<Stage, SpecError> {
    let at = "fit.inverse_dynamics";
    if spec.window.is_multiple_of(2) || !(2..=4).contains(&spec.order) || spec.window < spec.order + 2 {
        return Err(SpecError::at(
            at,
            format!(
                "window {} / order {}: need an odd window >= order + 2 and order in [2, 4]",
                spec.window, spec.order
            ),
        ));
    }
    let sc = e.build_selected()?.scenario.spec;
    if sc.controller.is_some() {
        return Err(SpecError::at(at, "needs an open-loop experiment (no [controller]): u(t) must be known"));
    }
    let plant = crate::scenario::plant(&sc.plant)?
        .ok_or_else(|| SpecError::at(at, "a kinematic plant has no force balance to invert"))?;
    if plant.dim() != 2 {
        return Err(SpecError::at(
            at,
            format!("needs a plant with states (x, v); this one has {}", plant.dim()),
        ));
    }
    let u = crate::scenario::signal::signal("input", &sc.input)?;
    let x = data.need("x", "inverse dynamics")?;
    if data.t.len() < spec.window {
        return Err(SpecError::at(
            at,
            format!("window {} is longer than the data ({} rows)", spec.window, data.t.len()),
        ));
    }
    let (v, a, slow) = match (spec.slow_window, spec.slow_below) {
        (None, None) => {
            let (v, a) = derivatives(&data.t, x, spec.window, spec.order);
            (v, a, 0)
        }
        (Some(long), Some(below)) => {
            if long % 2 == 0 || long <= spec.window || long > data.t.len() {
                return Err(SpecError::at(
                    format!("{at}.slow_window"),
                    format!(
                        "value {long}: need an odd window longer than `window` ({}) and no longer than the data ({} rows)",
                        spec.window,
                        data.t.len()
                    ),
                ));
            }
            if !(below.is_finite() && below > 0.0) {
                return Err(SpecError::at(
                    format!("{at}.slow_below"),
                    format!("value {below} is out of range: allowed (0, inf) m/s"),
                ));
            }
            two_window(&data.t, x, spec.window, long, spec.order, below)
        }
        _ => {
            return Err(SpecError::at(at, "`slow_window` and `slow_below` go together: give both or neither"))
        }
    };
    let w = data.fit.clone();
    let vi = plant.velocity_index();
    let f_hat: Vec<f64> = w
        .clone()
        .map(|i| {
            let (t, s) = (data.t[i], [x[i], v[i]]);
            let mut d0 = [0.0; 2];
            let mut d1 = [0.0; 2];
            plant.rhs(t, &s, u.value(t), 0.0, &mut d0);
            plant.rhs(t, &s, u.value(t), 1.0, &mut d1);
            let (alpha, beta) = (d0[vi], d0[vi] - d1[vi]);
            (alpha - a[i]) / beta
        })
        .collect();
    // the friction paths among the free ones, with their bounds and coordinates
    let idx: Vec<usize> = (0..free.paths.len()).filter(|&k| free.paths[k].starts_with("friction.")).collect();
    if idx.is_empty() {
        return Err(SpecError::at(at, "no friction parameter is free"));
    }
    let table = toml::Table::try_from(&sc.friction).map_err(|e| SpecError::at("friction", e.to_string()))?;
    let (model, rows) = friction_rows(&table, at)?;
    let ms = ModelSpec {
        label: "inverse_dynamics".into(),
        friction: None,
        free: idx.iter().map(|&k| free.paths[k].clone()).collect(),
        start: idx.iter().map(|&k| (free.paths[k].clone(), free.start[k])).collect(),
        bounds: idx
            .iter()
            .map(|&k| (free.paths[k].clone(), [free.coords[k].lo, free.coords[k].hi]))
            .collect(),
        linear: idx.iter().filter(|&&k| !free.coords[k].log).map(|&k| free.paths[k].clone()).collect(),
        multistart: None,
    };
    let sub = resolve(&ms, at, &rows, &[])?;
    let problem = PrescribedProblem {
        base: model.clone(),
        values: model.values(),
        index: sub.index.clone(),
        velocity: Arc::new(crate::model::input::Input::Pwl(w.clone().map(|i| (data.t[i], v[i])).collect())),
        t0: data.t[w.start],
        x0: x[w.start],
        times: data.t[w.clone()].into(),
        f: f_hat,
        rtol,
        steps_per_sample: super::prescribed::STEPS_PER_SAMPLE,
    };
    let fd_step = if opts.frozen { lm::FROZEN_FD_STEP } else { rtol.sqrt().clamp(1e-7, 1e-3) };
    let opts = lm::Options { max_iter: 100, fd_step, ..opts };
    let o = lm::minimise(&problem, &sub.coords, &sub.start, &opts, progress)
        .map_err(|e| SpecError::at(at, format!("the equation-error fit failed: {e}")))?;
    let st = stats::statistics(&o.jacobian, &o.r, &o.p);
    let parameters = ParamFit::list(&sub, &o, &st);
    for (j, &k) in idx.iter().enumerate() {
        let c = &free.coords[k];
        let lo = if c.log { c.lo.max(f64::MIN_POSITIVE) } else { c.lo };
        free.start[k] = o.p[j].clamp(lo, c.hi);
    }
    use super::lm::Problem as _;
    Ok(Stage {
        name: format!(
            "inverse dynamics: F = (alpha - a)/beta, v and a by a local polynomial (window {}, order {}{})",
            spec.window,
            spec.order,
            match (spec.slow_window, spec.slow_below) {
                (Some(long), Some(below)) =>
                    format!("; window {long} at {slow} slow samples, |v| < {below} m/s"),
                _ => String::new(),
            }
        ),
        parameters,
        fit: Goodness::of(&o.r, problem.measured()),
    })
}
