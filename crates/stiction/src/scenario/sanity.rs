//! Warnings on a run that is valid but probably not what its author meant: work that takes
//! minutes, a sample period or delay longer than the run, parameter magnitudes double
//! precision cannot carry. `validate` and `run` print them; the JSON summary keeps them.

use super::spec::ScenarioSpec;
use crate::core::ParamSpec;
use crate::model::input::Input;
use crate::sim::Options;

/// Every warning on the run's time scales: the work estimate, a sample period `ts` or a
/// computation delay not shorter than the run.
pub(super) fn warnings(spec: &ScenarioSpec, o: &Options, u: &Input, span: f64) -> Vec<String> {
    let mut w: Vec<String> = work_warning(spec, o, u, span).into_iter().collect();
    if let Some(s) = &spec.sampling {
        if s.ts >= span {
            w.push(format!(
                "sampling.ts = {} s is not shorter than the run ({span} s): the controller samples once, at the start",
                s.ts
            ));
        } else if s.delay > 0 && s.delay as f64 * s.ts >= span {
            w.push(format!(
                "sampling.delay = {} samples ({} s) is not shorter than the run ({span} s): \
                 no computed control reaches the plant",
                s.delay,
                s.delay as f64 * s.ts
            ));
        }
    }
    w
}

/// Magnitudes beyond which a parameter in SI units is almost surely a unit or typing
/// mistake, and double precision no longer resolves the model's scales against states of
/// order one (a bristle deflection `Fs/σ0 = 1e-300 m` beside `x = 1 m`).
const MAGNITUDE: (f64, f64) = (1e-15, 1e15);

/// A warning for each parameter of `[section]` whose nonzero magnitude lies outside
/// [`MAGNITUDE`].
pub(crate) fn magnitude_warnings(section: &str, specs: &[ParamSpec], values: &[f64]) -> Vec<String> {
    specs
        .iter()
        .zip(values)
        .filter(|(_, &v)| v.is_finite() && v != 0.0 && !(MAGNITUDE.0..=MAGNITUDE.1).contains(&v.abs()))
        .map(|(p, v)| {
            format!(
                "{section}.{} = {v:e} [{}] is outside {:e}..{:e} in magnitude: check the units; \
                 double precision cannot resolve the model's scales beside states of order one, \
                 so a run may 'succeed' with a meaningless result",
                p.name, p.unit, MAGNITUDE.0, MAGNITUDE.1
            )
        })
        .collect()
}

/// Steps (or samples) above which `validate` and `run` warn that a run will take long.
pub const WORK_WARN_STEPS: f64 = 1e7;

/// A warning when the least work the run needs — fixed steps `span/h`, samples `span/ts`,
/// sixteen steps per period of the fastest sine, `span/h_max` — exceeds [`WORK_WARN_STEPS`]
/// (about a second per 10^6 steps: minutes), with what bounds it.
fn work_warning(spec: &ScenarioSpec, o: &Options, u: &Input, span: f64) -> Option<String> {
    let mut least: Vec<(f64, String)> = Vec::new();
    if let (Some(h), true) = (o.h, !o.method.is_adaptive() || o.fixed_step) {
        least.push((span / h, format!("fixed steps of h = {h:e} s")));
    }
    if let Some(s) = &spec.sampling {
        least.push((span / s.ts, format!("samples of ts = {:e} s", s.ts)));
    }
    let hs = u.max_step().min(o.h_max);
    if hs.is_finite() {
        least.push((span / hs, format!("steps of at most {hs:.3e} s (input frequency or h_max)")));
    }
    let (n, why) = least.into_iter().max_by(|a, b| a.0.total_cmp(&b.0))?;
    (n > WORK_WARN_STEPS).then(|| {
        format!(
            "this run needs at least {n:.2e} {why} over {span} s: expect minutes or more (about 1 s per 1e6 steps); \
             bound it with solver.max_wall_s or solver.max_steps (now {})",
            o.max_steps
        )
    })
}
