//! LuGre stick-slip rig (paper Figs. 5-6, Table I): step-size independence of the exact
//! default, the lecture's "three solvers, three answers" for a naive explicit Euler, and the
//! step-size controllers on it.

use stiction::analysis::crossings::Crossings;
use stiction::analysis::period::from_crossings;
use stiction::model::friction::LuGre;
use stiction::model::presets::lugre_stick_slip_rig;
use stiction::sim::{Options, Sampling, Simulator, Status};
use stiction::solve::{Method, StepControl, Tolerance};

/// (period, number of slip onsets, status)
fn period(opts: Options) -> (f64, usize, Status) {
    let mut sys = lugre_stick_slip_rig();
    let x0 = sys.initial_state(&[0.0, 0.0]);
    let mut cx = Crossings::new(&mut sys, 1, 1e-3);
    let sol = Simulator::new(Options { sampling: Sampling::None, ..opts }).run(&mut cx, 0.0, &x0, 30.0);
    let p = from_crossings(&cx.up(0), 1).map_or(f64::NAN, |p| p.mean);
    (p, cx.up(0).len(), sol.status)
}

fn tol(rtol: f64) -> Options {
    Options { tol: Tolerance { rtol, atol: rtol * 1e-2 }, ..Options::default() }
}

#[test]
fn tightening_the_tolerance_100x_changes_the_period_by_less_than_1e_6() {
    let (p1, _, s1) = period(tol(1e-8));
    let (p2, _, s2) = period(tol(1e-10));
    assert_eq!((s1, s2), (Status::Success, Status::Success));
    let rel = (p1 - p2).abs() / p2;
    assert!(rel < 1e-6, "periods {p1} vs {p2}: relative change {rel:e}");
    // and the period is a stick-slip period of the right size (paper Fig. 6: a few seconds)
    assert!(p2 > 5.0 && p2 < 8.0, "{p2}");
}

#[test]
fn explicit_euler_at_a_coarse_step_gives_a_visibly_different_answer() {
    let (exact, n_exact, _) = period(tol(1e-10));
    assert_eq!(n_exact, 4, "four slip onsets in 30 s");
    // Explicit Euler at h = 1e-4 s (stable for the bristle pole) loses the stick phases:
    // after the first break-away it keeps sliding.
    let euler = Options { method: Method::Euler, h: Some(1e-4), fixed_step: true, ..Options::default() };
    let (pe, ne, _) = period(euler);
    assert!(ne != n_exact || (pe - exact).abs() / exact > 1e-3, "euler {pe} ({ne} onsets) vs exact {exact}");
    // A fine explicit RK4 run agrees with the exact one: the difference is the solver's.
    let rk4 = Options { method: Method::Rk4, h: Some(2e-5), fixed_step: true, ..Options::default() };
    let (pr, _, _) = period(rk4);
    assert!((pr - exact).abs() / exact < 1e-5, "rk4 {pr} vs {exact}");
}

#[test]
fn passivity_warning_matches_table_i() {
    // σ1 |v| <= 4 g(v) fails for |v| > 4 Fc/σ1 ≈ 0.01265 m/s (g ≈ Fc there).
    let w = LuGre::table1().passivity_violations();
    assert_eq!(w.len(), 1);
    assert!((w[0].0 - 4.0 / 1e5_f64.sqrt()).abs() < 1e-6, "{:?}", w);
    assert!(w[0].1.is_infinite());
    // velocity-dependent damping removes it
    let fixed = LuGre { vd: 1e-3, ..LuGre::table1() };
    assert!(fixed.passivity_violations().is_empty());
}

/// Runs the rig with `control` and with the integral controller at `opts`: the same x(30)
/// to `x_tol` (relative), rejections below `share` of the integral controller's, and the
/// same four slip onsets and period (at rtol 1e-8) as a 1e-10 run. Returns both runs' stats.
fn same_stick_slip_with_fewer_rejections(
    control: StepControl,
    opts: Options,
    share: f64,
    x_tol: f64,
) -> (stiction::solve::Stats, stiction::solve::Stats) {
    let run = |step_control| {
        let mut sys = lugre_stick_slip_rig();
        let x0 = sys.initial_state(&[0.0, 0.0]);
        let o = Options { sampling: Sampling::None, step_control, ..opts.clone() };
        Simulator::new(o).run(&mut sys, 0.0, &x0, 30.0)
    };
    let (i, p) = (run(StepControl::Integral), run(control));
    assert_eq!((i.status, p.status), (Status::Success, Status::Success));
    assert!(
        (p.stats.rejected as f64) < share * i.stats.rejected as f64,
        "rejections {} vs {}",
        p.stats.rejected,
        i.stats.rejected
    );
    let (xi, xp) = (i.x[0].last().unwrap(), p.x[0].last().unwrap());
    assert!((xi - xp).abs() < x_tol * xi.abs(), "x(30) {xi} vs {xp}");
    let o = Options { step_control: control, method: opts.method, ..tol(1e-8) };
    let (pp, n, s) = period(o);
    let (pi_, _, _) = period(tol(1e-10));
    assert_eq!((n, s), (4, Status::Success));
    assert!((pp - pi_).abs() < 1e-6 * pi_, "period {pp} vs {pi_}");
    (i.stats, p.stats)
}

/// The PI step-size controller (an option, not the default: on this rig it halves the
/// rejections but takes ~25 % more accepted steps, docs/PERFORMANCE.md) lands on the same
/// stick-slip: period to the run's tolerance, the same four slip onsets, fewer rejections.
#[test]
fn pi_step_control_gives_the_same_stick_slip_with_fewer_rejections() {
    same_stick_slip_with_fewer_rejections(StepControl::Pi, tol(1e-8), 2.0 / 3.0, 1e-7);
}

/// Gustafsson's predictive controller on rodasp at rtol 1e-6, where the integral one has 40 %
/// of its attempts rejected on the approach to each break-away (the error grows from step to
/// step): well under half the rejections and fewer right-hand sides for the same stick-slip.
#[test]
fn predictive_step_control_avoids_the_rejections_before_break_away() {
    let opts = Options { method: Method::Rodasp, ..tol(1e-6) };
    let (i, p) = same_stick_slip_with_fewer_rejections(StepControl::Predictive, opts, 0.5, 5e-6);
    assert!(p.rhs_evals < i.rhs_evals, "rhs calls {} vs {}", p.rhs_evals, i.rhs_evals);
}

/// Rodas5P (order 5, its own order-4 dense output) lands on the same stick-slip as the
/// default at 1e-10 — the period to 1e-6, the same four slip onsets, x(30) to 1e-6 — and
/// needs fewer steps than RODASP (order 4) at the same tight tolerance.
#[test]
fn rodas5p_gives_the_same_stick_slip_in_fewer_steps_than_rodasp() {
    let (p_ref, n_ref, _) = period(tol(1e-10));
    let (p, n, s) = period(Options { method: Method::Rodas5p, ..tol(1e-9) });
    assert_eq!((n, s), (n_ref, Status::Success));
    assert!((p - p_ref).abs() < 1e-6 * p_ref, "period {p} vs {p_ref}");
    let run = |method| {
        let mut sys = lugre_stick_slip_rig();
        let x0 = sys.initial_state(&[0.0, 0.0]);
        let o = Options { method, sampling: Sampling::None, ..tol(1e-9) };
        Simulator::new(o).run(&mut sys, 0.0, &x0, 30.0)
    };
    let (r4, r5, reference) = (run(Method::Rodasp), run(Method::Rodas5p), {
        let mut sys = lugre_stick_slip_rig();
        let x0 = sys.initial_state(&[0.0, 0.0]);
        Simulator::new(Options { sampling: Sampling::None, ..tol(1e-12) }).run(&mut sys, 0.0, &x0, 30.0)
    });
    let (x5, xr) = (r5.x[0].last().unwrap(), reference.x[0].last().unwrap());
    assert!((x5 - xr).abs() < 1e-6 * xr.abs(), "x(30) {x5} vs {xr}");
    assert!(
        r5.stats.accepted * 3 < r4.stats.accepted * 2,
        "steps {} vs {}",
        r5.stats.accepted,
        r4.stats.accepted
    );
}

/// With the predictive step-size controller Rodas5P's error on the rig follows its tolerance:
/// the largest position error on a 0.1 s grid (relative to the largest position) against a
/// 1e-12 run, over twelve tolerances from 1e-9 to 1e-8, stays within 5 rtol, half of them
/// within 2 rtol (measured: 0.2–4.3 rtol, median 1.6; before the reciprocals and the 3×3
/// inverse of 12-24, with other last bits, 0.6–4.3, median 1.35). The integral controller's
/// median is above 5 rtol (measured 13; before 8.8, up to 33): its steps grow into the creep
/// before each break-away, where the embedded estimate underrates the error
/// (`examples/rig_local_errors.rs`), which docs/experiment-files.md reports. Which single
/// tolerance lands where moves with the last bits of the arithmetic; these summaries did not.
#[test]
fn with_predictive_control_the_rig_error_follows_the_tolerance() {
    let grid = |step_control, rtol: f64, atol: f64| -> Vec<f64> {
        let mut sys = lugre_stick_slip_rig();
        let x0 = sys.initial_state(&[0.0, 0.0]);
        let o = Options {
            method: Method::Rodas5p,
            step_control,
            tol: Tolerance { rtol, atol },
            sampling: Sampling::Interval(0.1),
            ..Options::default()
        };
        let sol = Simulator::new(o).run(&mut sys, 0.0, &x0, 30.0);
        assert_eq!(sol.status, Status::Success);
        sol.x[0].clone()
    };
    let reference = grid(StepControl::Integral, 1e-12, 1e-14);
    let scale = reference.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let in_rtol = |control| -> Vec<f64> {
        let mut r: Vec<f64> =
            [1e-9, 1.5e-9, 2e-9, 2.5e-9, 3e-9, 3.5e-9, 4e-9, 4.5e-9, 5e-9, 6e-9, 8e-9, 1e-8]
                .iter()
                .map(|&rtol| {
                    let x = grid(control, rtol, rtol * 1e-2);
                    assert_eq!(x.len(), reference.len());
                    x.iter().zip(&reference).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale / rtol
                })
                .collect();
        r.sort_by(f64::total_cmp);
        r
    };
    let (pred, int) = (in_rtol(StepControl::Predictive), in_rtol(StepControl::Integral));
    let median = |r: &[f64]| 0.5 * (r[5] + r[6]);
    assert!(pred[11] <= 5.0 && median(&pred) <= 2.0, "predictive: errors / rtol {pred:.2?}");
    assert!(median(&int) > 5.0, "integral: errors / rtol {int:.2?}");
}
