//! Continuous sliding-mode control run exactly (Filippov sliding with the equivalent control)
//! against closed forms: reaching and arrival times of the time-optimal terminal law with and
//! without Coulomb friction, the exponential sliding phase of the linear relay law, and the
//! sampled law converging onto the continuous one.

use crate::common;

use common::closed_loop;
use stiction::model::control::*;
use stiction::model::friction::{Coulomb, FrictionModel, Viscous};
use stiction::sim::{Sampling, Solution, Status};

fn time_of(sol: &Solution, kind: &str) -> f64 {
    sol.events.iter().find(|e| e.kind == kind).unwrap_or_else(|| panic!("no {kind}: {:?}", sol.events)).t
}

fn tsmc(f: Box<dyn FrictionModel>, t_end: f64) -> Solution {
    let law = SlidingMode { k: 1.0, surface: Surface::TimeOptimal { alpha: 0.6, m: 0.1 } };
    let (sol, _) =
        closed_loop(0.1, f, Box::new(law), Reference::Constant(0.0), None, -1.0, t_end, Sampling::EverySteps);
    assert_eq!(sol.status, Status::Success);
    sol
}

/// Time-optimal TSMC from rest at -1 with acceleration `a1` towards the surface
/// `s = e + c e'|e'|` and deceleration `a2` along it: reaching and arrival times.
fn tsmc_times(a1: f64, a2: f64, c: f64) -> (f64, f64) {
    let t1 = 1.0 / (0.5 * a1 + c * a1 * a1).sqrt();
    (t1, t1 + a1 * t1 / a2)
}

#[test]
fn time_optimal_tsmc_reaches_the_origin_at_the_closed_form_time_and_stays() {
    let sol = tsmc(Box::new(Viscous::new(0.0).unwrap()), 1.5);
    let (m, u, alpha) = (0.1, 1.0, 0.6);
    let (t1, t_arrive) = tsmc_times(u / m, u / (2.0 * alpha * m), alpha * m / u);
    assert!((t_arrive - 2.0 * ((alpha + 0.5) * m / u).sqrt()).abs() < 1e-14, "lecture formula");
    assert!((time_of(&sol, "sliding") - t1).abs() < 1e-9, "{}", time_of(&sol, "sliding"));
    assert!((time_of(&sol, "target_reached") - t_arrive).abs() < 1e-9);
    let (x, v) = (sol.column("x").unwrap(), sol.column("v").unwrap());
    let k = sol.t.iter().position(|&t| t > t_arrive + 1e-6).unwrap();
    assert!(x[k..].iter().chain(&v[k..]).all(|z| z.abs() < 1e-9), "rests at the origin");
    assert!(sol.stats.accepted < 500, "no chattering: {} steps", sol.stats.accepted);
    // on the surface the equivalent control is -U/(2 alpha) for e' > 0
    let u_col = sol.column("u").unwrap();
    let mid = sol.t.iter().position(|&t| t > 0.5 * (t1 + t_arrive)).unwrap();
    assert!((u_col[mid] + u / (2.0 * alpha)).abs() < 1e-9, "u_eq = {}", u_col[mid]);
}

#[test]
fn time_optimal_tsmc_with_coulomb_friction_slides_and_sticks_at_the_origin() {
    let fc = 0.3;
    let sol = tsmc(Box::new(Coulomb::new(fc, fc).unwrap()), 1.5);
    let (m, u, alpha) = (0.1, 1.0, 0.6);
    // friction slows the reaching phase; along the surface the law cancels it
    let (t1, t_arrive) = tsmc_times((u - fc) / m, u / (2.0 * alpha * m), alpha * m / u);
    assert!((time_of(&sol, "sliding") - t1).abs() < 1e-9);
    assert!((time_of(&sol, "stick") - t_arrive).abs() < 1e-9, "{:?}", sol.events);
    assert!(sol.last_state()[0].abs() < 1e-9 && sol.last_state()[1] == 0.0);
    assert_eq!(sol.events.last().unwrap().kind, "stick", "no slip after the arrival");
}

#[test]
fn linear_relay_slides_exponentially_with_the_equivalent_control() {
    // m = 1, k = 2, lambda = 1 from x = -1: reach s = v + x = 0 at t_r = sqrt(2) - 1, then
    // x = x_r exp(-(t - t_r)) with u_eq = m lambda^2 x = x
    let law = SlidingMode { k: 2.0, surface: Surface::Linear { lambda: 1.0 } };
    let f = Box::new(Viscous::new(0.0).unwrap());
    let (sol, _) = closed_loop(
        1.0,
        f,
        Box::new(law),
        Reference::Constant(0.0),
        None,
        -1.0,
        6.0,
        Sampling::Interval(0.05),
    );
    let t_r = 2f64.sqrt() - 1.0;
    assert!((time_of(&sol, "sliding") - t_r).abs() < 1e-10);
    let x_r = -1.0 + t_r * t_r;
    let (x, u) = (sol.column("x").unwrap(), sol.column("u").unwrap());
    for (k, &t) in sol.t.iter().enumerate().filter(|(_, &t)| t > t_r) {
        let exact = x_r * (-(t - t_r)).exp();
        assert!((x[k] - exact).abs() < 1e-8 * exact.abs().max(1e-3), "t {t}: {} vs {exact}", x[k]);
        assert!((u[k] - x[k]).abs() < 1e-8, "u_eq at t {t}");
    }
    // a smooth exponential at rtol 1e-11 with an order-3 method: some 10^4 steps; chattering
    // through sgn(s) would take millions (it stopped at max_steps before this treatment)
    assert!(sol.stats.accepted < 20_000, "{} steps", sol.stats.accepted);
}

#[test]
fn sampled_sliding_mode_converges_onto_the_continuous_filippov_solution() {
    let law = || Box::new(SlidingMode { k: 2.0, surface: Surface::Linear { lambda: 1.0 } });
    let run = |sampler: Option<Sampler>| {
        let f = Box::new(Coulomb::new(0.3, 0.3).unwrap());
        let (sol, _) = closed_loop(
            1.0,
            f,
            law(),
            Reference::Constant(0.0),
            sampler,
            -1.0,
            4.0,
            Sampling::Interval(0.01),
        );
        assert_eq!(sol.status, Status::Success);
        sol.column("x").unwrap().to_vec()
    };
    let cont = run(None);
    let dev = |ts: f64| {
        let s = run(Some(Sampler { ts, delay: 0, counts_per_unit: None, t_first: 0.0 }));
        cont.iter().zip(&s).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
    };
    let (d1, d2) = (dev(1e-3), dev(1e-4));
    println!("max |x_cont - x_sampled|: ts 1e-3 {d1:e}, 1e-4 {d2:e}");
    assert!(d2 < 1e-3 && d1 / d2 > 5.0, "first-order convergence: {d1:e} {d2:e}");
}

#[test]
fn twisting_reaches_the_origin_at_the_zeno_time_and_rests_there() {
    // alpha = 0.4 < 1/2: the surface is not attractive, each crossing switches u = -+U and the
    // half-cycles shrink by rho = sqrt((1/2A - c)/(1/2A + c)), A = U/m, c = alpha m/U: the
    // origin is reached after infinitely many switches at t1 + v1 (1 + rho)/(A (1 - rho)).
    let (m, u, alpha) = (0.1, 1.0, 0.4);
    let law = SlidingMode { k: u, surface: Surface::TimeOptimal { alpha, m } };
    let f = Box::new(Viscous::new(0.0).unwrap());
    let (sol, _) =
        closed_loop(m, f, Box::new(law), Reference::Constant(0.0), None, -1.0, 1.5, Sampling::EverySteps);
    assert_eq!(sol.status, Status::Success);
    let (a, c) = (u / m, alpha * m / u);
    let rho = ((0.5 / a - c) / (0.5 / a + c)).sqrt();
    let (t1, _) = tsmc_times(a, 1.0, c);
    let t_zeno = t1 + a * t1 * (1.0 + rho) / (a * (1.0 - rho));
    let switches: Vec<f64> = sol.events.iter().filter(|e| e.kind == "relay_switch").map(|e| e.t).collect();
    assert!((switches[0] - t1).abs() < 1e-9);
    for w in switches.windows(3).take(8) {
        let ratio = (w[2] - w[1]) / (w[1] - w[0]);
        assert!((ratio - rho).abs() < 1e-6, "interval ratio {ratio} vs {rho}");
    }
    assert!(
        (time_of(&sol, "target_reached") - t_zeno).abs() < 1e-9,
        "{} vs {t_zeno}",
        time_of(&sol, "target_reached")
    );
    let last = sol.last_state();
    assert!(last[0].abs() < 1e-9 && last[1].abs() < 1e-9, "rests at the origin: {last:?}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]
    /// A linear relay law `u = -k sgn(v + lambda x)` stronger than the friction, started at rest
    /// where the surface can be held all the way in (m lambda^2 |x0| < k - Fc, so
    /// |u_eq| <= m lambda^2 |x| + Fc < k): it reaches the surface once, slides into the
    /// set-point and rests there, with a handful of events and no chattering.
    #[test]
    fn linear_relay_with_coulomb_friction_slides_into_the_target_and_rests(
        m in 0.1f64..5.0, lambda in 0.5f64..5.0, fc in 0.0f64..1.0, margin in 0.2f64..3.0, xi in -0.9f64..0.9,
    ) {
        let x0 = xi * margin / (m * lambda * lambda);
        let law = SlidingMode { k: fc + margin, surface: Surface::Linear { lambda } };
        let fb = Feedback::new(Box::new(law), Reference::Constant(0.0), Actuator::default(), None);
        let mut sys = stiction::model::system::FrictionSystem::with_actuation(
            Box::new(stiction::model::plant::Mass::new(m, 0.0).unwrap()),
            Box::new(Coulomb::new(fc, fc).unwrap()),
            stiction::model::stick_slip::Treatment::Exact,
            Actuation::Feedback(fb),
        );
        let x = sys.initial_state(&[x0, 0.0]);
        let opts = stiction::sim::Options { sampling: Sampling::None, ..stiction::sim::Options::default() };
        // reaching takes at most sqrt(2 |x0| m / margin); on the surface |x| decays as exp(-lambda t)
        let t_end = 2.0 * (2.0 * x0.abs() * m / margin).sqrt() + 40.0 / lambda;
        let sol = stiction::sim::Simulator::new(opts).run(&mut sys, 0.0, &x, t_end);
        proptest::prop_assert_eq!(&sol.status, &Status::Success);
        let last = sol.last_state();
        proptest::prop_assert!(last[0].abs() < 1e-9 + 1e-12 * x0.abs() && last[1].abs() < 1e-9, "{:?}", last);
        let kinds: Vec<&str> = sol.events.iter().map(|e| e.kind).collect();
        proptest::prop_assert!(!kinds.contains(&"relay_switch") && kinds.len() <= 4, "{:?}", kinds);
    }
}

#[test]
fn feedforward_narrows_the_relay_needed_to_slide_on_a_moving_reference() {
    // sine tracking on a mass with viscous friction: holding the surface needs
    // u_eq = m r'' + sigma2 v - m lambda e' ~ up to 0.56 N; a relay of k = 0.2 N alone cannot
    // slide, with model-based feedforward (F_model(r') + m r'') in the interval centre it can
    let run = |ff: bool| {
        let law: Box<dyn Controller> =
            Box::new(SlidingMode { k: 0.2, surface: Surface::Linear { lambda: 5.0 } });
        let f = Viscous::new(0.5).unwrap();
        let law: Box<dyn Controller> = if ff {
            Box::new(Compensated::new(law, Feedforward { model: Box::new(f.clone()), mass: 1.0 }))
        } else {
            law
        };
        let r = Reference::Sine { offset: 0.0, amplitude: 0.5, omega: 1.0, phase: 0.0 };
        let (sol, _) = closed_loop(1.0, Box::new(f), law, r, None, 0.0, 12.0, Sampling::Interval(0.01));
        assert_eq!(sol.status, Status::Success);
        let (t, x) = (&sol.t, sol.column("x").unwrap());
        // the weak relay needs a few switches to reach the surface (from 5.9 s with feedforward)
        let err = t
            .iter()
            .zip(x)
            .filter(|(t, _)| **t > 10.0)
            .map(|(t, x)| (x - 0.5 * t.sin()).abs())
            .fold(0.0, f64::max);
        (err, sol.events.last().map(|e| e.kind))
    };
    let ((with, last_with), (without, last_without)) = (run(true), run(false));
    println!("late error with feedforward {with:e} ({last_with:?}), without {without:e} ({last_without:?})");
    assert!(with < 1e-9 && last_with == Some("sliding"), "slides on the reference");
    assert!(without > 1e-2, "cannot hold the surface");
}

#[test]
fn time_optimal_tsmc_at_alpha_one_half_does_not_depend_on_the_tolerance() {
    // Regression: at alpha = 1/2 the equivalent control is exactly -U, on the edge of the
    // band, and round-off chose between sliding and a relay switch: the arrival came out
    // 0.632480 at rtol 1e-8, 0.6324555 at 1e-10, 0.632476 at 1e-12. Closed form
    // T = 2 sqrt(m |x0| / U) with m 0.1, U 1, x0 -1.
    let src = |rtol: f64| {
        format!(
            "[experiment]\nname = \"t\"\nt_end = 1.0\n[plant]\ntype = \"mass\"\nm = 0.1\n\
             [friction]\nmodel = \"viscous\"\nsigma2 = 0.0\n[controller]\ntype = \"time_optimal_smc\"\n\
             u_max = 1.0\nalpha = 0.5\nm = 0.1\n[initial]\nx = -1.0\n[solver]\nrtol = {rtol:e}\natol = {:e}\n",
            rtol * 1e-2
        )
    };
    let t_closed = 2.0 * (0.1f64 * 1.0 / 1.0).sqrt();
    for rtol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14] {
        let r = stiction::Experiment::from_toml(&src(rtol)).unwrap().run().unwrap();
        assert!(r.status.is_success(), "rtol {rtol}: {:?}", r.status);
        let arrive = r.event_times("target_reached");
        assert_eq!(arrive.len(), 1, "rtol {rtol}: {:?}", r.events.by_kind);
        assert!((arrive[0] - t_closed).abs() < 1e-9, "rtol {rtol}: arrival {} vs {t_closed}", arrive[0]);
        assert!(r.final_state[0].abs() < 1e-9 && r.final_state[1].abs() < 1e-9, "{:?}", r.final_state);
        assert_eq!(r.events.by_kind.get("relay_switch"), None, "rtol {rtol}: {:?}", r.events.by_kind);
    }
}
