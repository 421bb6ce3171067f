//! The stick/slip mode machine against closed-form solutions.

use std::f64::consts::PI;
use stiction::model::friction::{Coulomb, CoulombViscous, FrictionModel, Karnopp, Stribeck};
use stiction::model::input::Input;
use stiction::model::plant::{FirstOrderDrive, Mass};
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Solution, Status};
use stiction::solve::{Method, Tolerance};

fn tight() -> Options {
    Options { tol: Tolerance { rtol: 1e-11, atol: 1e-13 }, ..Options::default() }
}

fn run(
    plant: Mass,
    f: Box<dyn FrictionModel>,
    t: Treatment,
    u: Input,
    x0: [f64; 2],
    t_end: f64,
    o: Options,
) -> Solution {
    let mut sys = FrictionSystem::new(Box::new(plant), f, t, u);
    let x = sys.initial_state(&x0);
    Simulator::new(o).run(&mut sys, 0.0, &x, t_end)
}

#[test]
fn coulomb_oscillator_loses_2fc_over_k_per_half_cycle_and_sticks_at_the_exact_time() {
    // m ẍ + k x + F = 0, Coulomb Fc = 1, Fs = 1.2; start x0 = 10.5 Fc/k at rest.
    let (m, k, fc, fs): (f64, f64, f64, f64) = (2.0, 8.0, 1.0, 1.2);
    let w = (k / m).sqrt();
    let x0 = 10.5 * fc / k;
    for method in [Method::Ros34pw2, Method::Rodas5p, Method::Dp5] {
        let o = Options { method, ..tight() };
        let sol = run(
            Mass::new(m, k).unwrap(),
            Box::new(Coulomb::new(fc, fs).unwrap()),
            Treatment::Exact,
            Input::Constant(0.0),
            [x0, 0.0],
            20.0,
            o,
        );
        assert_eq!(sol.status, Status::Success);
        let kinds: Vec<&str> = sol.events.iter().map(|e| e.kind).collect();
        // break-away at t = 0 (|k x0| > Fs), four reversals, then stick at the fifth extreme.
        assert_eq!(
            kinds,
            ["slip", "reversal", "reversal", "reversal", "reversal", "stick"],
            "{:?}",
            sol.events
        );
        for (n, e) in sol.events.iter().skip(1).enumerate() {
            let n = n + 1;
            assert!(
                (e.t - n as f64 * PI / w).abs() < 1e-9,
                "extreme {n} at {} vs {}",
                e.t,
                n as f64 * PI / w
            );
        }
        let xf = sol.last_state()[0];
        let expect = -(x0 - 10.0 * fc / k); // |x_5| = x0 − 5·2Fc/k, sign (−1)^5
        assert!((xf - expect).abs() < 1e-9, "rest at {xf}, expected {expect}");
        assert!(xf.abs() <= fs / k);
        // the amplitude sequence between reversals
        let x = sol.column("x").unwrap();
        for (n, e) in sol.events.iter().skip(1).enumerate() {
            let i = sol.t.iter().position(|&t| t == e.t).unwrap();
            let want = (-1f64).powi(n as i32 + 1) * (x0 - 2.0 * (n as f64 + 1.0) * fc / k);
            assert!((x[i] - want).abs() < 1e-9, "extreme {}: {} vs {want}", n + 1, x[i]);
        }
    }
}

#[test]
fn pd_plus_coulomb_comes_to_rest_inside_the_equilibrium_set() {
    // PD + Coulomb: m ẍ = −Kp x − Kd ẋ − Fc sgn ẋ  ≡ mass on a spring Kp with Coulomb +
    // viscous (σ2 = Kd) friction. Rest must lie in |x| <= Fc/Kp (here Fs = Fc).
    let (kp, kd, fc) = (4.0, 0.5, 1.0);
    for x0 in [-3.0, -1.1, 0.7, 2.0, 5.0] {
        for v0 in [-2.0, 0.0, 1.5] {
            let f = CoulombViscous::new(fc, fc, kd).unwrap();
            let sol = run(
                Mass::new(1.0, kp).unwrap(),
                Box::new(f),
                Treatment::Exact,
                Input::Constant(0.0),
                [x0, v0],
                40.0,
                tight(),
            );
            assert_eq!(sol.status, Status::Success);
            let last = sol.events.last().expect("must stick");
            assert_eq!(last.kind, "stick");
            let xf = sol.last_state();
            assert!(xf[0].abs() <= fc / kp + 1e-12, "x0={x0} v0={v0}: rest {}", xf[0]);
            assert_eq!(xf[1], 0.0);
        }
    }
}

#[test]
fn free_coulomb_motion_follows_the_phase_plane_parabola_and_stops_exactly() {
    // m ẍ = −Fc sgn ẋ: x = xs − m ẋ²/(2 Fc sgn ẋ), stop at t = m v0/Fc.
    let (m, fc, v0, x0) = (3.0, 1.5, 2.0, 0.25);
    let sol = run(
        Mass::new(m, 0.0).unwrap(),
        Box::new(Coulomb::new(fc, 2.0).unwrap()),
        Treatment::Exact,
        Input::Constant(0.0),
        [x0, v0],
        10.0,
        tight(),
    );
    let xs = x0 + m * v0 * v0 / (2.0 * fc);
    let (x, v) = (sol.column("x").unwrap(), sol.column("v").unwrap());
    for k in 0..sol.t.len() {
        assert!((x[k] - (xs - m * v[k] * v[k] / (2.0 * fc))).abs() < 1e-9, "t={} off the parabola", sol.t[k]);
    }
    assert_eq!(sol.events.len(), 1);
    assert_eq!(sol.events[0].kind, "stick");
    assert!((sol.events[0].t - m * v0 / fc).abs() < 1e-12);
    assert!((sol.last_state()[0] - xs).abs() < 1e-12);
}

#[test]
fn ramp_break_away_happens_when_the_force_reaches_fs() {
    // u = r t on a mass at rest: stuck (v ≡ 0 exactly) until r t = Fs, then
    // v = ∫ (r t − Fc)/m dt from t_b.
    let (m, fc, fs, r) = (1.0, 1.0, 1.5, 0.5);
    let tb = fs / r;
    let sol = run(
        Mass::new(m, 0.0).unwrap(),
        Box::new(Coulomb::new(fc, fs).unwrap()),
        Treatment::Exact,
        Input::Ramp { start: 0.0, offset: 0.0, rate: r },
        [0.0, 0.0],
        5.0,
        tight(),
    );
    assert_eq!(sol.events.len(), 1);
    assert_eq!(sol.events[0].kind, "slip");
    assert!((sol.events[0].t - tb).abs() < 1e-12, "{}", sol.events[0].t);
    let v = sol.column("v").unwrap();
    for (k, &t) in sol.t.iter().enumerate() {
        let want = if t <= tb { 0.0 } else { (r * (t * t - tb * tb) / 2.0 - fc * (t - tb)) / m };
        assert!((v[k] - want).abs() < 1e-9, "t={t}: v={} want {want}", v[k]);
        if t < tb {
            assert_eq!(v[k], 0.0);
        }
    }
}

#[test]
fn karnopp_model_and_karnopp_treatment_break_away_on_the_ramp() {
    // In the band, F = clamp(u, −Fs, Fs): the mass stays exactly at rest until u = Fs,
    // then v = r (t − tb)²/(2m) until it leaves the band.
    let (m, fc, fs, r, dv) = (1.0, 1.0, 1.5, 0.5, 1e-3);
    let tb = fs / r;
    let u = Input::Ramp { start: 0.0, offset: 0.0, rate: r };
    let model = run(
        Mass::new(m, 0.0).unwrap(),
        Box::new(Karnopp::new(fc, fs, 0.0, dv).unwrap()),
        Treatment::Exact,
        u.clone(),
        [0.0, 0.0],
        4.0,
        tight(),
    );
    let treat = run(
        Mass::new(m, 0.0).unwrap(),
        Box::new(Coulomb::new(fc, fs).unwrap()),
        Treatment::Karnopp { dv },
        u,
        [0.0, 0.0],
        4.0,
        tight(),
    );
    for sol in [&model, &treat] {
        assert_eq!(sol.status, Status::Success);
        let v = sol.column("v").unwrap();
        for (k, &t) in sol.t.iter().enumerate() {
            if t <= tb {
                assert_eq!(v[k], 0.0, "t={t}");
            } else if v[k] < dv * 0.999 {
                let want = r * (t - tb).powi(2) / (2.0 * m);
                assert!((v[k] - want).abs() < 1e-9, "t={t}: {} vs {want}", v[k]);
            }
        }
    }
    // both leave the band at the same instant: tb + sqrt(2 m dv / r)
    let leave = |sol: &Solution| {
        let v = sol.column("v").unwrap();
        sol.t[v.iter().position(|&v| v >= dv).unwrap()]
    };
    let want = tb + (2.0 * m * dv / r).sqrt();
    assert!((leave(&model) - want).abs() < 1e-3 && (leave(&treat) - want).abs() < 1e-3);
}

#[test]
fn first_order_drive_with_sign_friction_sticks_when_the_input_is_inside_the_bound() {
    // Lecture case (ii): ẇ + D w + sgn(w) = u. With u = 0.8 < 1 from rest: stays stuck;
    // with u = 1.5: w → (u − 1)/D exponentially.
    let (d, fc) = (2.0, 1.0);
    for (u, w_inf) in [(0.8, 0.0), (1.5, 0.25)] {
        let mut sys = FrictionSystem::new(
            Box::new(FirstOrderDrive::new(1.0, d).unwrap()),
            Box::new(Coulomb::new(fc, fc).unwrap()),
            Treatment::Exact,
            Input::Constant(u),
        );
        let x = sys.initial_state(&[0.0, 0.0]);
        let sol = Simulator::new(tight()).run(&mut sys, 0.0, &x, 5.0);
        let w = sol.column("w").unwrap();
        for (k, &t) in sol.t.iter().enumerate() {
            let want = w_inf * (1.0 - (-d * t).exp());
            assert!((w[k] - want).abs() < 1e-9, "u={u} t={t}: {} vs {want}", w[k]);
        }
    }
}

#[test]
fn stribeck_map_works_with_every_treatment_and_only_exact_sticks() {
    let f = Stribeck::default();
    let mk = |t| {
        run(
            Mass::new(1.0, 2.0).unwrap(),
            Box::new(f.clone()),
            t,
            Input::Constant(0.0),
            [1.0, 0.0],
            10.0,
            Options { sampling: Sampling::None, ..tight() },
        )
    };
    let exact = mk(Treatment::Exact);
    let tanh = mk(Treatment::Tanh { eps: 1e-4 });
    let karnopp = mk(Treatment::Karnopp { dv: 1e-4 });
    for s in [&exact, &tanh, &karnopp] {
        assert_eq!(s.status, Status::Success, "{:?}", s.status);
    }
    let xe = exact.last_state();
    assert_eq!(xe[1], 0.0, "exact ends truly stuck");
    assert!(xe[0].abs() * 2.0 <= 1.5);
    // tanh has no true stick: the spring creeps the mass on towards x = 0
    let xt = tanh.last_state();
    assert!(xt[0].abs() < xe[0].abs() || xt[1] != 0.0);
}

#[test]
fn regression_stuck_contact_under_a_sine_force_breaks_away_despite_long_steps() {
    // Stuck, the state is constant and the error estimate allows huge steps; the guard
    // Fs − |u(t)| dipped below zero and recovered inside one step and the break-away was
    // missed. u = 1.5 sin t must break away at sin t = Fs/1.5.
    let mut sys = FrictionSystem::new(
        Box::new(FirstOrderDrive::new(1.0, 1.0).unwrap()),
        Box::new(Coulomb::new(1.0, 1.0).unwrap()),
        Treatment::Exact,
        Input::Sine { offset: 0.0, amplitude: 1.5, omega: 1.0, phase: 0.0 },
    );
    let x = sys.initial_state(&[0.0, 0.0]);
    let sol = Simulator::new(tight()).run(&mut sys, 0.0, &x, 4.0 * PI);
    assert_eq!(sol.events[0].kind, "slip");
    assert!((sol.events[0].t - (1.0f64 / 1.5).asin()).abs() < 1e-12, "{:?}", sol.events[0]);
    assert!(sol.events.iter().filter(|e| e.kind == "stick").count() >= 3);
}
