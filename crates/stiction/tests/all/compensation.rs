//! Compensation and the other laws under friction against closed forms and exact references:
//! disturbance observer, Coulomb feedforward, anti-windup, sliding modes, the friction
//! observer, and one evaluation of a continuous loop (the PID/PD/PI laws: `control.rs`).

use crate::common;

use common::closed_loop;
use stiction::model::control::*;
use stiction::model::friction::{Coulomb, Viscous};
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Solution, Status};

#[test]
fn disturbance_observer_removes_the_offset_of_a_constant_load_under_pd() {
    // PD alone under a 0.5 N load rests at e = 0.5/Kp; with the DOB the load is cancelled.
    let run = |dob: bool| {
        let pd: Box<dyn Controller> = Box::new(Pid::pd(4.0, 2.0));
        let law: Box<dyn Controller> = if dob {
            Box::new(Compensated::new(pd, DisturbanceObserver { mass: 1.0, tau: 0.05 }))
        } else {
            pd
        };
        let mut fb = Feedback::new(law, Reference::Constant(1.0), Actuator::default(), None);
        fb.disturbance = stiction::model::input::Input::Constant(-0.5);
        let mut sys = FrictionSystem::with_actuation(
            Box::new(Mass::new(1.0, 0.0).unwrap()),
            Box::new(Viscous::new(0.1).unwrap()),
            Treatment::Exact,
            Actuation::Feedback(fb),
        );
        let x = sys.initial_state(&[0.0, 0.0]);
        Simulator::new(Options::default()).run(&mut sys, 0.0, &x, 20.0).last_state()[0]
    };
    let (plain, with) = (run(false), run(true));
    assert!((1.0 - plain - 0.5 / 4.0).abs() < 1e-6, "PD offset {plain}");
    assert!((1.0 - with).abs() < 1e-6, "DOB: {with}");
}

#[test]
fn coulomb_feedforward_shrinks_the_tracking_error_of_a_sine() {
    use stiction::model::friction::CoulombViscous;
    let run = |ff: bool| {
        let f = CoulombViscous::new(0.5, 0.5, 0.1).unwrap();
        let pd: Box<dyn Controller> = Box::new(Pid::pd(20.0, 5.0));
        let law: Box<dyn Controller> = if ff {
            Box::new(Compensated::new(pd, Feedforward { model: Box::new(f.clone()), mass: 1.0 }))
        } else {
            pd
        };
        let r = Reference::Sine { offset: 0.0, amplitude: 0.5, omega: 1.0, phase: 0.0 };
        let (sol, _) = closed_loop(1.0, Box::new(f), law, r, None, 0.0, 12.0, Sampling::Interval(0.01));
        let (t, x) = (&sol.t, sol.column("x").unwrap());
        t.iter().zip(x).filter(|(t, _)| **t > 6.0).map(|(t, x)| (x - 0.5 * t.sin()).abs()).fold(0.0, f64::max)
    };
    let (plain, with) = (run(false), run(true));
    assert!(with < plain / 5.0, "feedforward {with} vs plain {plain}");
}

#[test]
fn anti_windup_cuts_the_overshoot_of_a_saturated_pi() {
    let run = |aw: AntiWindup| {
        let pid = Pid { kp: 10.0, ki: 20.0, kd: 4.0, tf: 0.0, anti_windup: aw, mass_ff: 0.0 };
        // digital PID at 1 kHz (the continuous clamping law, sliding along the limit, is
        // checked in tests/all/anti_windup.rs)
        let sampler = Sampler { ts: 1e-3, delay: 0, counts_per_unit: None, t_first: 0.0 };
        let fb = Feedback::new(
            Box::new(pid),
            Reference::Constant(1.0),
            Actuator { saturation: Some(1.0), pwm_levels: None },
            Some(sampler),
        );
        let mut sys = FrictionSystem::with_actuation(
            Box::new(Mass::new(1.0, 0.0).unwrap()),
            Box::new(Viscous::new(0.5).unwrap()),
            Treatment::Exact,
            Actuation::Feedback(fb),
        );
        let x = sys.initial_state(&[0.0, 0.0]);
        let sol = Simulator::new(Options { sampling: Sampling::Interval(0.01), ..Options::default() })
            .run(&mut sys, 0.0, &x, 30.0);
        (sol.column("x").unwrap().iter().fold(0.0f64, |m, v| m.max(*v)), sol.last_state()[0])
    };
    let (none, _) = run(AntiWindup::None);
    let (clamp, end_c) = run(AntiWindup::Clamping);
    let (back, end_b) = run(AntiWindup::BackCalculation { tt: 0.5 });
    assert!(clamp < none && back < none, "overshoot: none {none}, clamping {clamp}, back-calculation {back}");
    assert!((end_c - 1.0).abs() < 1e-3 && (end_b - 1.0).abs() < 1e-3);
}

#[test]
fn relay_and_terminal_sliding_modes_bring_the_mass_to_the_origin() {
    for surface in [Surface::Linear { lambda: 2.0 }, Surface::Terminal { beta: 1.0, q_over_p: 0.6 }] {
        let law = SlidingMode { k: 2.0, surface };
        let sampler = Sampler { ts: 1e-4, delay: 0, counts_per_unit: None, t_first: 0.0 };
        let (sol, _) = closed_loop(
            1.0,
            Box::new(Coulomb::new(0.3, 0.3).unwrap()),
            Box::new(law),
            Reference::Constant(0.0),
            Some(sampler),
            1.0,
            6.0,
            Sampling::None,
        );
        assert_eq!(sol.status, Status::Success);
        let x = sol.last_state();
        assert!(x[0].abs() < 1e-3 && x[1].abs() < 1e-2, "{surface:?}: {x:?}");
    }
}

#[test]
fn friction_observer_on_the_dynamic_extended_law_converges_onto_the_true_friction() {
    use stiction::model::friction::CoulombViscous;
    // true friction: Coulomb 0.4 N + viscous 0.5 N s/m; sine tracking under PD
    let f = CoulombViscous::new(0.4, 0.4, 0.5).unwrap();
    let run = |observe: bool| {
        // inertia feedforward m r̈ in both runs, so the remaining error is friction's
        let pd: Box<dyn Controller> = Box::new(Pid { mass_ff: 1.0, ..Pid::pd(30.0, 8.0) });
        let law: Box<dyn Controller> = if observe {
            let obs = FrictionObserver { mass: 1.0, d: 0.5, b: 0.01, c: 0.4, sigma: 3e4, l1: 500.0, l2: 2e4 };
            Box::new(Compensated::new(pd, obs))
        } else {
            pd
        };
        let r = Reference::Sine { offset: 0.0, amplitude: 0.5, omega: 1.0, phase: 0.0 };
        let (sol, _) =
            closed_loop(1.0, Box::new(f.clone()), law, r, None, 0.0, 15.0, Sampling::Interval(0.01));
        sol
    };
    let (plain, obs) = (run(false), run(true));
    let err = |s: &Solution| {
        let (t, x) = (&s.t, s.column("x").unwrap());
        t.iter().zip(x).filter(|(t, _)| **t > 8.0).map(|(t, x)| (x - 0.5 * t.sin()).abs()).fold(0.0, f64::max)
    };
    assert!(err(&obs) < err(&plain) / 3.0, "observer {} vs plain {}", err(&obs), err(&plain));
    // in sliding, the estimate equals the true friction force
    let (t, fr, fv, fc) = (
        &obs.t,
        obs.column("friction").unwrap(),
        obs.column("fv_hat").unwrap(),
        obs.column("fc_hat").unwrap(),
    );
    let v = obs.column("v").unwrap();
    let mut checked = 0;
    for k in 0..t.len() {
        if t[k] > 8.0 && v[k].abs() > 0.2 {
            assert!(
                (fv[k] + fc[k] - fr[k]).abs() < 0.05,
                "t {}: estimate {} vs {}",
                t[k],
                fv[k] + fc[k],
                fr[k]
            );
            checked += 1;
        }
    }
    assert!(checked > 100);
}

#[test]
fn one_evaluation_of_a_continuous_loop_gives_the_force_and_rates_of_two() {
    // the right-hand side evaluates the reference and the law once (`continuous_loop`) for
    // the force and the state rates; that must be what `u` and `derivatives` give apart —
    // it holds because no law's output reads the plant acceleration
    use stiction::model::friction::LuGre;
    let laws: Vec<(&str, Box<dyn Controller>, Actuator)> = vec![
        (
            "pid",
            Box::new(Pid { kp: 3.0, ki: 4.0, kd: 6.0, tf: 0.0, anti_windup: AntiWindup::None, mass_ff: 0.0 }),
            Actuator::default(),
        ),
        (
            "pid, filter, clamping, |u| <= 1",
            Box::new(Pid {
                kp: 10.0,
                ki: 20.0,
                kd: 3.0,
                tf: 0.01,
                anti_windup: AntiWindup::Clamping,
                mass_ff: 0.2,
            }),
            Actuator { saturation: Some(1.0), pwm_levels: None },
        ),
        (
            "pid, back-calculation, |u| <= 1",
            Box::new(Pid {
                kp: 10.0,
                ki: 20.0,
                kd: 4.0,
                tf: 0.0,
                anti_windup: AntiWindup::BackCalculation { tt: 0.5 },
                mass_ff: 0.0,
            }),
            Actuator { saturation: Some(1.0), pwm_levels: None },
        ),
        (
            "pd + disturbance observer",
            Box::new(Compensated::new(
                Box::new(Pid::pd(4.0, 2.0)),
                DisturbanceObserver { mass: 1.0, tau: 0.05 },
            )),
            Actuator::default(),
        ),
        (
            "pid + LuGre feedforward",
            Box::new(Compensated::new(
                Box::new(Pid {
                    kp: 20.0,
                    ki: 2.0,
                    kd: 5.0,
                    tf: 0.0,
                    anti_windup: AntiWindup::None,
                    mass_ff: 0.0,
                }),
                Feedforward { model: Box::new(LuGre::table1()), mass: 1.0 },
            )),
            Actuator::default(),
        ),
        ("pi velocity", Box::new(PiVelocity { kp: 2.0, ki: 3.0 }), Actuator::default()),
        // a clamping PID inside a compensator whose estimate rate is known: the rates read `a`
        (
            "clamping pid + disturbance observer, |u| <= 1",
            Box::new(Compensated::new(
                Box::new(Pid {
                    kp: 10.0,
                    ki: 20.0,
                    kd: 3.0,
                    tf: 0.0,
                    anti_windup: AntiWindup::Clamping,
                    mass_ff: 0.0,
                }),
                DisturbanceObserver { mass: 1.0, tau: 0.05 },
            )),
            Actuator { saturation: Some(1.0), pwm_levels: None },
        ),
    ];
    for (name, law, act) in laws {
        // the law by itself, for the values the loop must give
        let own = law.clone_box();
        let band = act.saturation.map(|m| (-m, m));
        let n = law.n_states();
        assert!(n > 0, "{name}: a law with states");
        // a clamping law's mode state takes its values inside (0), on an edge (±1), beyond (±2)
        let mode = law.state_names().iter().position(|s| s == "clamp_mode");
        let mut fb = Feedback::new(
            law,
            Reference::Sine { offset: 0.2, amplitude: 0.5, omega: 1.3, phase: 0.1 },
            act,
            None,
        );
        let (reference, disturbance) = (
            fb.reference.clone(),
            stiction::model::input::Input::Sine { offset: -0.1, amplitude: 0.2, omega: 2.0, phase: 0.0 },
        );
        fb.disturbance = disturbance.clone();
        let act = Actuation::Feedback(fb);
        for k in 0..40 {
            let s = k as f64;
            let (t, x, v, a) = (0.37 * s, (0.9 * s).sin(), 0.5 * (1.7 * s).cos(), 2.0 * (0.3 * s).sin());
            let mut xc: Vec<f64> = (0..n).map(|i| 0.1 * (s + i as f64).cos()).collect();
            if let Some(m) = mode {
                xc[m] = [0.0, 1.0, -1.0, 2.0, -2.0][k % 5];
            }
            // what the law sees without and with the plant acceleration
            let (r, r_dot, r_ddot) = reference.eval(t);
            let sig0 = Signals {
                t,
                x,
                v,
                r,
                r_dot,
                r_ddot,
                r_jerk: reference.jerk(t),
                a: 0.0,
                u_band: band,
                u_band_rate: 0.0,
            };
            let sig = Signals { a, ..sig0 };
            // the contract the single evaluation rests on: the output does not read `a`
            let raw = own.output(&sig0, &xc);
            assert_eq!(
                raw.to_bits(),
                own.output(&sig, &xc).to_bits(),
                "{name}: output reads a at sample {k}"
            );
            // (inside the limit at the start: the applied output is the commanded one)
            let ev = act.continuous_loop(t, x, v, &xc).expect("a continuous loop");
            let u = raw + disturbance.value(t);
            assert_eq!(ev.u.to_bits(), u.to_bits(), "{name}: force at sample {k}");
            assert_eq!(act.u(t, x, v, &xc).to_bits(), u.to_bits(), "{name}: u at sample {k}");
            let (mut want, mut fused, mut apart) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            own.derivatives(&sig, &xc, raw, raw, &mut want);
            act.rates(&ev, a, &xc, &mut fused);
            act.derivatives(t, x, v, a, &xc, &mut apart);
            assert_eq!(fused, want, "{name}: rates at sample {k}");
            assert_eq!(apart, want, "{name}: derivatives at sample {k}");
        }
    }
}
