//! Dynamic friction models against closed-form solutions and their defining properties.

use proptest::prelude::*;
use std::f64::consts::PI;
use stiction::model::friction::{Dahl, ElastoPlastic, FrictionModel, LuGre, MaxwellSlip};
use stiction::model::input::Input;
use stiction::model::kinematic::KinematicDrive;
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Status};
use stiction::solve::Tolerance;

fn tight(sampling: Sampling) -> Options {
    Options { tol: Tolerance { rtol: 1e-11, atol: 1e-16 }, sampling, ..Options::default() }
}

#[test]
fn lugre_constant_velocity_transient_is_the_exact_exponential() {
    // At constant v the z equation is linear: z(t) = z_ss + (z0 − z_ss) exp(−σ0|v| t / g(v)).
    let m = LuGre::table1();
    for (v, z0) in [(2e-3, -1e-5), (-0.05, 3e-6), (1e-4, 0.0)] {
        let mut sys = KinematicDrive::new(Box::new(m.clone()), Input::Constant(v));
        let tau = m.g(v) / (m.sigma0 * f64::abs(v));
        let sol =
            Simulator::new(tight(Sampling::Interval(tau / 4.0))).run(&mut sys, 0.0, &[0.0, z0], 8.0 * tau);
        assert_eq!(sol.status, Status::Success);
        let zss = v.signum() * m.g(v) / m.sigma0;
        let z = sol.column("z").unwrap();
        for (k, &t) in sol.t.iter().enumerate() {
            let want = zss + (z0 - zss) * (-t / tau).exp();
            assert!((z[k] - want).abs() < 1e-9 * zss.abs(), "v={v} t={t}: {} vs {want}", z[k]);
        }
    }
}

#[test]
fn dahl_monotone_motion_follows_the_exponential_force_displacement_curve() {
    // i = 1, v > 0 from F = 0: dF/dx = σ (1 − F/Fc) ⇒ F(x) = Fc (1 − exp(−σ x / Fc)).
    let m = Dahl::new(2e4, 1.3, 1.0).unwrap();
    let mut sys = KinematicDrive::new(Box::new(m.clone()), Input::Constant(1e-3));
    let sol = Simulator::new(tight(Sampling::Interval(0.01))).run(&mut sys, 0.0, &[0.0, 0.0], 1.0);
    let (x, f) = (sol.column("x").unwrap(), sol.column("dahl_force").unwrap());
    for k in 0..sol.t.len() {
        let want = m.fc * (1.0 - (-m.sigma * x[k] / m.fc).exp());
        assert!((f[k] - want).abs() < 1e-9, "x={}: {} vs {want}", x[k], f[k]);
    }
    // i = 2 approaches Fc algebraically: F(x) = Fc (1 − 1/(1 + σ x/Fc)).
    let m2 = Dahl::new(2e4, 1.3, 2.0).unwrap();
    let mut sys = KinematicDrive::new(Box::new(m2.clone()), Input::Constant(1e-3));
    let sol = Simulator::new(tight(Sampling::Interval(0.01))).run(&mut sys, 0.0, &[0.0, 0.0], 1.0);
    let (x, f) = (sol.column("x").unwrap(), sol.column("dahl_force").unwrap());
    for k in 0..sol.t.len() {
        let want = m2.fc * (1.0 - 1.0 / (1.0 + m2.sigma * x[k] / m2.fc));
        assert!((f[k] - want).abs() < 1e-9, "i=2 x={}: {} vs {want}", x[k], f[k]);
    }
}

#[test]
fn maxwell_slip_reversals_obey_masings_rule() {
    // x = A sin(ω t): virgin curve up to x_r = A, then the reversal branch
    // F = F_r − 2 F_v((x_r − x)/2) down to −A, then F = F_r2 + 2 F_v((x − x_r2)/2).
    let m = MaxwellSlip::default();
    let (a, w) = (1e-5, 2.0 * PI);
    let v = Input::Sine { offset: 0.0, amplitude: a * w, omega: w, phase: PI / 2.0 };
    let mut sys = KinematicDrive::new(Box::new(m.clone()), v);
    let x0 = vec![0.0; 1 + m.n_states()];
    let sol = Simulator::new(tight(Sampling::Interval(1e-3))).run(&mut sys, 0.0, &x0, 1.25);
    assert_eq!(sol.status, Status::Success);
    assert!(sol.events.len() >= 6, "element switches located: {}", sol.events.len());
    let (x, f) = (sol.column("x").unwrap(), sol.column("friction").unwrap());
    let fr = m.virgin_curve(a);
    let fr2 = fr - 2.0 * m.virgin_curve(a);
    for (k, &t) in sol.t.iter().enumerate() {
        let want = if t <= 0.25 {
            m.virgin_curve(x[k])
        } else if t <= 0.75 {
            fr - 2.0 * m.virgin_curve((a - x[k]) / 2.0)
        } else {
            fr2 + 2.0 * m.virgin_curve((x[k] + a) / 2.0)
        };
        assert!((f[k] - want).abs() < 1e-9, "t={t}: F={} Masing {want}", f[k]);
    }
    // the loop closes: back at x = A the force is F_r again (return-point memory)
    let last = *f.last().unwrap();
    assert!((last - fr).abs() < 1e-9, "{last} vs {fr}");
}

/// Mean position per forcing period under `u = 0.45 + 0.35 sin(ω t)` (below break-away).
fn positions_per_cycle(f: Box<dyn FrictionModel>) -> Vec<f64> {
    let mut sys = FrictionSystem::new(
        Box::new(Mass::new(1.0, 0.0).unwrap()),
        f,
        Treatment::Exact,
        Input::Sine { offset: 0.45, amplitude: 0.35, omega: 2.0 * PI, phase: 0.0 },
    );
    let x0 = sys.initial_state(&[0.0, 0.0]);
    let opts = Options {
        tol: Tolerance { rtol: 1e-10, atol: 1e-15 },
        sampling: Sampling::Interval(1.0),
        ..Options::default()
    };
    let sol = Simulator::new(opts).run(&mut sys, 0.0, &x0, 12.0);
    assert_eq!(sol.status, Status::Success);
    sol.column("x").unwrap().to_vec()
}

#[test]
fn elasto_plastic_does_not_drift_under_small_oscillating_force_where_lugre_drifts() {
    let lugre = positions_per_cycle(Box::new(LuGre::table1()));
    let ep = positions_per_cycle(Box::new(ElastoPlastic { z_ba: 0.9e-5, ..ElastoPlastic::default() }));
    // after the transient (4 cycles), per-cycle drift
    let drift = |x: &[f64]| (x[12] - x[4]) / 8.0;
    let (dl, de) = (drift(&lugre), drift(&ep));
    let elastic = 0.8 / 1e5; // peak elastic deflection [m]
    assert!(de.abs() < 1e-9 * elastic, "elasto-plastic drifts {de:e} m/cycle");
    assert!(dl > 1e-4 * elastic, "LuGre should creep forward, got {dl:e} m/cycle");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// |z(0)| <= Fs/σ0 implies |z(t)| <= Fs/σ0 under arbitrary velocity input.
    #[test]
    fn lugre_bristle_stays_in_its_invariant_set(
        vs in proptest::collection::vec(-0.05f64..0.05, 6..12),
        z0 in -1.0f64..1.0,
    ) {
        let m = LuGre::table1();
        let bound = m.fs / m.sigma0;
        let pts: Vec<(f64, f64)> = vs.iter().enumerate().map(|(k, v)| (k as f64 * 0.01, *v)).collect();
        let t_end = pts.last().unwrap().0 + 0.01;
        let mut sys = KinematicDrive::new(Box::new(m), Input::Pwl(pts.into()));
        let sol = Simulator::new(tight(Sampling::EverySteps)).run(&mut sys, 0.0, &[0.0, z0 * bound], t_end);
        prop_assert_eq!(&sol.status, &Status::Success);
        for z in sol.column("z").unwrap() {
            prop_assert!(z.abs() <= bound * (1.0 + 1e-9), "|z| = {} > {}", z.abs(), bound);
        }
    }
}

#[test]
fn gms_with_fast_attraction_and_flat_stribeck_curve_matches_maxwell_slip() {
    // Regression (element re-fired on round-off just after sticking at its limit).
    // Two independent models of the same physics: GMS with C → ∞ and s(v) ≡ Fc is
    // Maxwell-slip with w_i = ν_i Fc.
    use stiction::model::friction::Gms;
    let g = Gms { fs: 1.0, fc: 1.0, c: 1e7, sigma2: 0.0, ..Gms::default() };
    let ms = MaxwellSlip::new(g.k.clone(), g.nu.iter().map(|n| n * g.fc).collect(), 0.0).unwrap();
    let (a, w) = (1e-5, 2.0 * PI);
    let v = Input::Sine { offset: 0.0, amplitude: a * w, omega: w, phase: PI / 2.0 };
    let run = |f: Box<dyn FrictionModel>| {
        let n = f.n_states();
        let mut sys = KinematicDrive::new(f, v.clone());
        let sol = Simulator::new(tight(Sampling::Interval(1e-3))).run(&mut sys, 0.0, &vec![0.0; 1 + n], 1.25);
        assert_eq!(sol.status, Status::Success);
        let kinds: Vec<&str> = sol.events.iter().map(|e| e.kind).collect();
        assert!(kinds.len() >= 6, "{kinds:?}");
        sol.column("friction").unwrap().to_vec()
    };
    let (fg, fm) = (run(Box::new(g)), run(Box::new(ms)));
    for k in 0..fg.len() {
        assert!((fg[k] - fm[k]).abs() < 2e-3, "sample {k}: GMS {} vs Maxwell-slip {}", fg[k], fm[k]);
    }
}
