//! Feedback control with friction against closed forms: PID + Coulomb stick durations and
//! the constant ratio of rest errors, PD + Coulomb equilibrium set, time-optimal TSMC
//! convergence time, PI velocity critical damping, sample instants without drift.

use crate::common;

use common::closed_loop;
use stiction::model::control::*;
use stiction::model::friction::{Coulomb, Viscous};
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Status};

#[test]
fn pid_coulomb_stuck_durations_follow_the_force_balance_and_rest_errors_shrink_by_a_constant_ratio() {
    let (kp, ki, kd, fc) = (4.0, 2.0, 1.0, 0.5);
    let (sol, _) = closed_loop(
        1.0,
        Box::new(Coulomb::new(fc, fc).unwrap()),
        Box::new(Pid::pid(kp, ki, kd)),
        Reference::Constant(1.0),
        None,
        0.0,
        40.0,
        Sampling::EverySteps,
    );
    assert_eq!(sol.status, Status::Success);
    let (t, x, integ) = (&sol.t, sol.column("x").unwrap(), sol.column("integral_e").unwrap());
    let mut rest = Vec::new();
    let ev = &sol.events;
    for w in ev.windows(2).filter(|w| w[0].kind == "stick" && w[1].kind == "slip") {
        // state at the stick instant (the sample after the event is the post-event state)
        let k = t.iter().rposition(|&s| s == w[0].t).unwrap();
        let (e, i0) = (1.0 - x[k], integ[k]);
        // stuck: e constant, I grows at rate e; break-away when Kp e + Ki I reaches sgn(e)·Fc
        let t_b = w[0].t + ((e.signum() * fc - kp * e) / ki - i0) / e;
        assert!((w[1].t - t_b).abs() < 1e-8 * t_b, "stuck until {} vs force balance {t_b}", w[1].t);
        rest.push(e);
    }
    assert!(rest.len() >= 5, "{rest:?}");
    let ratios: Vec<f64> = rest.windows(2).map(|r| r[1] / r[0]).collect();
    for q in &ratios[..4] {
        assert!((q / ratios[0] - 1.0).abs() < 1e-6, "ratios {ratios:?}");
    }
    assert!(ratios[0].abs() < 1.0, "convergence, only asymptotic");
}

#[test]
fn stick_condition_is_the_force_balance_not_the_sum_of_magnitudes() {
    // |Ki I + Kp e| <= Fc holds while |Ki I| + |Kp e| > Fc when the terms have opposite
    // signs: the mass must stay stuck (the lecture's condition would say it slips).
    let (kp, ki, fc) = (4.0, 2.0, 0.5);
    let law = Pid::pid(kp, ki, 0.0);
    let s = Signals { x: 0.9, r: 1.0, ..Signals::default() }; // e = 0.1, Kp e = 0.4
    let integral = -0.1; // Ki I = -0.2: force -0.2 + 0.4 = 0.2 inside the bound, |.|+|.| = 0.6 > Fc
    let u = law.output(&s, &[integral]);
    assert!((u - 0.2).abs() < 1e-15);
    assert!(u.abs() <= fc && (ki * integral).abs() + (kp * 0.1f64).abs() > fc);
    // and the simulator holds it: start at rest there, it stays stuck until I has grown
    let fb = Feedback::new(Box::new(law), Reference::Constant(1.0), Actuator::default(), None);
    let mut sys = FrictionSystem::with_actuation(
        Box::new(Mass::new(1.0, 0.0).unwrap()),
        Box::new(Coulomb::new(fc, fc).unwrap()),
        Treatment::Exact,
        Actuation::Feedback(fb),
    );
    let mut x0 = sys.initial_state(&[0.9, 0.0]);
    x0[2] = integral;
    let sol = Simulator::new(Options::default()).run(&mut sys, 0.0, &x0, 1.0);
    assert!(sol.events.is_empty(), "{:?}", sol.events);
    assert_eq!(sol.last_state()[1], 0.0);
}

#[test]
fn pd_coulomb_rests_inside_the_equilibrium_set() {
    let (kp, fc) = (2.0, 0.3);
    for x0 in [-3.0, 0.0, 0.5, 2.7] {
        let (sol, _) = closed_loop(
            1.0,
            Box::new(Coulomb::new(fc, fc).unwrap()),
            Box::new(Pid::pd(kp, 0.5)),
            Reference::Constant(1.0),
            None,
            x0,
            30.0,
            Sampling::None,
        );
        let x = sol.last_state();
        assert_eq!(x[1], 0.0);
        assert!((1.0 - x[0]).abs() <= fc / kp + 1e-12, "x0 {x0}: rest {}", x[0]);
    }
}

#[test]
fn pd_coulomb_extremes_decay_about_the_shifted_equilibria_in_closed_form() {
    // each slip phase in direction d is a damped oscillator about x*_d = r - Fc d/Kp: the next
    // extreme is x*_d - q (x_n - x*_d), q = exp(-pi zeta/sqrt(1 - zeta^2)), half a damped period later
    let (m, kp, kd, fc, r) = (1.0, 2.0, 0.5, 0.3, 1.0);
    let (sol, _) = closed_loop(
        m,
        Box::new(Coulomb::new(fc, fc).unwrap()),
        Box::new(Pid::pd(kp, kd)),
        Reference::Constant(r),
        None,
        -3.0,
        30.0,
        Sampling::EverySteps,
    );
    let zeta = kd / (2.0 * (kp * m).sqrt());
    let wd = (kp / m).sqrt() * (1.0 - zeta * zeta).sqrt();
    let q = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    let x = sol.column("x").unwrap();
    // extremes: the velocity-zero events (reversals, and the final stick)
    let ext: Vec<(f64, f64)> = sol
        .events
        .iter()
        .filter(|e| e.kind == "reversal" || e.kind == "stick")
        .map(|e| (e.t, x[sol.t.iter().rposition(|&t| t == e.t).unwrap()]))
        .collect();
    assert!(ext.len() >= 3, "{:?}", sol.events);
    let mut prev = (0.0, -3.0);
    for &(t, xn) in &ext {
        let d = if xn > prev.1 { 1.0 } else { -1.0 }; // direction of the half cycle just ended
        let x_star = r - fc * d / kp;
        let expect = x_star - q * (prev.1 - x_star);
        assert!((xn - expect).abs() < 1e-9, "extreme {xn} vs {expect}");
        assert!((t - prev.0 - std::f64::consts::PI / wd).abs() < 1e-9, "half period at {t}");
        prev = (t, xn);
    }
    assert!((r - prev.1).abs() <= fc / kp, "rests inside the equilibrium set");
}

#[test]
fn time_optimal_tsmc_converges_at_the_closed_form_time() {
    // m = 0.1, U = 1, alpha = 0.6 from (-1, 0): T = 2 sqrt((alpha + 1/2) m |x10| / U).
    let (m, u, alpha): (f64, f64, f64) = (0.1, 1.0, 0.6);
    let t_conv = 2.0 * ((alpha + 0.5) * m * 1.0 / u).sqrt();
    let law = SlidingMode { k: u, surface: Surface::TimeOptimal { alpha, m } };
    for ts in [1e-3, 1e-4] {
        let sampler = Sampler { ts, delay: 0, counts_per_unit: None, t_first: 0.0 };
        let (sol, _) = closed_loop(
            m,
            Box::new(Viscous::new(0.0).unwrap()),
            Box::new(law.clone()),
            Reference::Constant(0.0),
            Some(sampler),
            -1.0,
            1.0,
            Sampling::Interval(1e-4),
        );
        assert_eq!(sol.status, Status::Success);
        let x = sol.column("x").unwrap();
        let at = |t: f64| x[(t / 1e-4).round() as usize];
        // still far at 0.9 T, converged (to the sampling band ~ U ts²/m) shortly after T
        assert!(at(0.9 * t_conv).abs() > 1e-3);
        let band = 50.0 * u * ts * ts / m + 1e-9;
        assert!(at(t_conv + 20.0 * ts).abs() < band.max(2e-4), "ts {ts}: x(T+) = {}", at(t_conv + 20.0 * ts));
        assert!(at(0.99).abs() < band, "ts {ts}: x(end) = {}", at(0.99));
    }
}

#[test]
fn pi_velocity_control_is_critically_damped_at_kp_plus_sigma_equal_sqrt_4_m_ki() {
    // v = 1 − (1 + ω t) e^{−ω t}·(...) for the critical case: with zero initial states
    // the closed loop m v'' + (Kp+σ) v' + Ki v = Kp r' + Ki r (step r = 1 at t = 0+):
    // V(s) = (Kp s + Ki)/(m s² + (Kp+σ) s + Ki) · 1/s, ω = sqrt(Ki/m):
    // v(t) = 1 − e^{−ωt} (1 + ω t) + (Kp/m) t e^{−ωt}.
    let (kp, ki, sigma) = (3.0, 4.0, 1.0);
    let w = 2.0;
    let (sol, _) = closed_loop(
        1.0,
        Box::new(Viscous::new(sigma).unwrap()),
        Box::new(PiVelocity { kp, ki }),
        Reference::Constant(1.0),
        None,
        0.0,
        6.0,
        Sampling::Interval(0.01),
    );
    let v = sol.column("v").unwrap();
    for (k, &t) in sol.t.iter().enumerate() {
        let want = 1.0 - (-w * t).exp() * (1.0 + w * t) + kp * t * (-w * t).exp();
        assert!((v[k] - want).abs() < 1e-8, "t {t}: {} vs {want}", v[k]);
    }
    // under-damped (σ − δ) oscillates around 1, over-damped (σ + δ) creeps up more slowly
    let (under, _) = closed_loop(
        1.0,
        Box::new(Viscous::new(sigma - 0.9).unwrap()),
        Box::new(PiVelocity { kp, ki }),
        Reference::Constant(1.0),
        None,
        0.0,
        6.0,
        Sampling::Interval(0.01),
    );
    let vu = under.column("v").unwrap();
    let crossings = vu.windows(2).filter(|w| (w[0] - 1.0) * (w[1] - 1.0) < 0.0).count();
    assert!(crossings >= 2, "under-damped crosses the reference repeatedly");
}

#[test]
fn sampled_updates_land_on_their_instants_over_a_million_samples() {
    let ts = 1e-4;
    let sampler = Sampler { ts, delay: 1, counts_per_unit: Some(1e5), t_first: 0.0 };
    let (sol, sys) = closed_loop(
        1.0,
        Box::new(Coulomb::new(0.5, 0.5).unwrap()),
        Box::new(Pid::pid(2.0, 0.0, 0.0)),
        Reference::Constant(0.0),
        Some(sampler),
        0.1,
        1e6 * ts,
        Sampling::None,
    );
    assert_eq!(sol.status, Status::Success);
    let Actuation::Feedback(f) = sys.actuation() else { unreachable!() };
    assert_eq!(f.late_samples(), 0);
    assert_eq!(f.samples(), 1_000_000); // t_0 … t_{10^6 − 1}; the end time is not a sample
}
