//! Clamping anti-windup (conditional integration) in continuous use, solved exactly: where
//! the integrator winds the output out and the stopped integrator lets it fall back, the
//! output slides along the limit. Checked against the tolerance (a result must not change with
//! the step size) and against the digital law as its sample period shrinks.

use stiction::model::control::*;
use stiction::model::friction::Coulomb;
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Solution, Status};
use stiction::solve::Tolerance;

/// PID 10/20/3 with clamping, |u| <= 1 N, unit mass, Coulomb 0.1 N, step to 1.
fn run(sampler: Option<Sampler>, rtol: f64, sampling: Sampling) -> Solution {
    run_with(AntiWindup::Clamping, sampler, rtol, sampling)
}

fn pid(anti_windup: AntiWindup) -> Box<dyn Controller> {
    Box::new(Pid { kp: 10.0, ki: 20.0, kd: 3.0, tf: 0.0, anti_windup, mass_ff: 0.0 })
}

fn run_with(anti_windup: AntiWindup, sampler: Option<Sampler>, rtol: f64, sampling: Sampling) -> Solution {
    run_law(pid(anti_windup), sampler, rtol, sampling)
}

fn run_law(law: Box<dyn Controller>, sampler: Option<Sampler>, rtol: f64, sampling: Sampling) -> Solution {
    let act = Actuator { saturation: Some(1.0), pwm_levels: None };
    let fb = Feedback::new(law, Reference::Constant(1.0), act, sampler);
    let mut sys = FrictionSystem::with_actuation(
        Box::new(Mass::new(1.0, 0.0).unwrap()),
        Box::new(Coulomb::new(0.1, 0.1).unwrap()),
        Treatment::Exact,
        Actuation::Feedback(fb),
    );
    let x = sys.initial_state(&[0.0, 0.0]);
    let opts = Options { tol: Tolerance { rtol, atol: 1e-13 }, sampling, ..Options::default() };
    let sol = Simulator::new(opts).run(&mut sys, 0.0, &x, 10.0);
    assert_eq!(sol.status, Status::Success);
    sol
}

/// The same law at rtol 1e-8 and 1e-11: the same events, at times within 1e-6 s; returns the
/// fine run.
fn tolerance_independent(law: impl Fn() -> Box<dyn Controller>) -> Solution {
    let (coarse, fine) =
        (run_law(law(), None, 1e-8, Sampling::EverySteps), run_law(law(), None, 1e-11, Sampling::EverySteps));
    assert_eq!(coarse.events.len(), fine.events.len(), "{:?}", fine.events);
    for (a, b) in coarse.events.iter().zip(&fine.events) {
        assert!(
            a.kind == b.kind && (a.t - b.t).abs() < 1e-6,
            "{} at {} vs {} at {}",
            a.kind,
            a.t,
            b.kind,
            b.t
        );
    }
    let (a, b) = (coarse.last_state(), fine.last_state());
    assert!((a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6, "{a:?} vs {b:?}");
    fine
}

#[test]
fn continuous_clamping_slides_along_the_limit_and_does_not_change_with_the_tolerance() {
    let fine = tolerance_independent(|| pid(AntiWindup::Clamping));
    let kinds: Vec<&str> = fine.events.iter().map(|e| e.kind).collect();
    assert!(kinds.iter().filter(|k| **k == "output_held").count() >= 2, "{kinds:?}");
    assert!(fine.stats.accepted < 100_000, "{} steps", fine.stats.accepted);
    // while held, the output is the limit itself, and it leaves the limit continuously
    let (u, mode) = (fine.column("u").unwrap(), fine.column("clamp_mode").unwrap());
    let held: Vec<usize> = (0..u.len()).filter(|&k| mode[k].abs() == 1.0).collect();
    assert!(held.len() >= 2 && held.iter().all(|&k| u[k].abs() == 1.0), "{held:?}");
    for w in fine.events.windows(2).filter(|w| w[0].kind == "output_held") {
        let at: Vec<f64> = (0..u.len()).filter(|&k| fine.t[k] == w[1].t).map(|k| u[k]).collect();
        assert!(
            at.len() >= 2 && at.iter().all(|u| (u.abs() - 1.0).abs() < 1e-9),
            "{} at {}: u {at:?}",
            w[1].kind,
            w[1].t
        );
    }
}

#[test]
fn the_digital_clamping_law_converges_onto_the_continuous_solution() {
    let cont = run(None, 1e-10, Sampling::Interval(0.01));
    let dev = |ts: f64| {
        let s = run(
            Some(Sampler { ts, delay: 0, counts_per_unit: None, t_first: 0.0 }),
            1e-10,
            Sampling::Interval(0.01),
        );
        let (a, b) = (cont.column("x").unwrap(), s.column("x").unwrap());
        a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
    };
    let (d1, d2) = (dev(1e-3), dev(1e-4));
    println!("max |x_cont - x_sampled|: ts 1e-3 {d1:e}, 1e-4 {d2:e}");
    assert!(d2 < 1e-3 && d1 / d2 > 5.0, "first order: {d1:e} {d2:e}");
}

#[test]
fn plain_saturation_is_a_located_mode_and_does_not_change_with_the_tolerance() {
    // without a law of its own at the limit, the actuator's saturation is a located mode:
    // the right-hand side has no clamp kink inside a step
    for aw in [AntiWindup::None, AntiWindup::BackCalculation { tt: 0.5 }] {
        let fine = tolerance_independent(|| pid(aw));
        let kinds: Vec<&str> = fine.events.iter().map(|e| e.kind).collect();
        assert!(kinds.contains(&"saturated") && kinds.contains(&"desaturated"), "{aw:?}: {kinds:?}");
        let u = fine.column("u").unwrap();
        let worst = u.iter().fold(0.0f64, |m, u| m.max(u.abs()));
        assert!(worst <= 1.0 + 1e-9, "the output passes the limit only by the event bracket: {worst}");
    }
}

#[test]
fn clamping_under_a_disturbance_observer_slides_along_the_shifted_limit() {
    // the limit is on u_pid + d_hat: the PID's band moves with -d_hat, at the observer's rate
    let law = || -> Box<dyn Controller> {
        Box::new(Compensated::new(pid(AntiWindup::Clamping), DisturbanceObserver { mass: 1.0, tau: 0.05 }))
    };
    let fine = tolerance_independent(law);
    let kinds: Vec<&str> = fine.events.iter().map(|e| e.kind).collect();
    assert!(kinds.iter().filter(|k| **k == "output_held").count() >= 2, "{kinds:?}");
    // held: the total output is the limit itself
    let (u, mode) = (fine.column("u").unwrap(), fine.column("clamp_mode").unwrap());
    let held: Vec<usize> = (0..u.len()).filter(|&k| mode[k].abs() == 1.0).collect();
    assert!(
        !held.is_empty() && held.iter().all(|&k| (u[k].abs() - 1.0).abs() < 1e-12),
        "{:?}",
        held.iter().map(|&k| u[k]).collect::<Vec<_>>()
    );
    // the digital law converges onto it
    let cont = run_law(law(), None, 1e-10, Sampling::Interval(0.01));
    let dev = |ts: f64| {
        let s = run_law(
            law(),
            Some(Sampler { ts, delay: 0, counts_per_unit: None, t_first: 0.0 }),
            1e-10,
            Sampling::Interval(0.01),
        );
        let (a, b) = (cont.column("x").unwrap(), s.column("x").unwrap());
        a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
    };
    // the digital law chatters along the moving limit: it converges, at an observed order of
    // about 0.7 over these periods (3.4e-4, 7.6e-5, 1.3e-5 when this was written)
    let (d1, d2, d3) = (dev(1e-3), dev(1e-4), dev(1e-5));
    println!("DOB: max |x_cont - x_sampled|: ts 1e-3 {d1:e}, 1e-4 {d2:e}, 1e-5 {d3:e}");
    assert!(d3 < 3e-5 && d2 / d3 > 3.0 && d1 / d2 > 3.0, "converges: {d1:e} {d2:e} {d3:e}");
}
