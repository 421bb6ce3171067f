//! The exact sampled-data map against the general simulator and linear algebra, and the
//! closed-form stability boundaries against the eigenvalue grid.

use stiction::analysis::sampled_map::{MapState, SampledDrive};
use stiction::analysis::sampled_stability::*;
use stiction::model::control::{Actuation, Actuator, Feedback, Pid, Reference, Sampler};
use stiction::model::friction::CoulombViscous;
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Status};
use stiction::solve::Tolerance;

fn drive(m: f64, c: f64, f: f64, kp: f64, kd: f64, ts: f64, delay: u8) -> SampledDrive {
    SampledDrive { m, c, f, f_neg: None, kp, kd, ts, delay }
}

/// The same loop through the general simulator: mass, Coulomb + viscous friction with
/// Fs = Fc = F, sampled PD with ZOH and delay.
fn general(d: &SampledDrive, x0: f64, v0: f64, n: usize) -> (Vec<f64>, Vec<f64>, u64) {
    let fb = Feedback::new(
        Box::new(Pid::pd(d.kp, d.kd)),
        Reference::Constant(0.0),
        Actuator::default(),
        Some(Sampler { ts: d.ts, delay: d.delay as usize, counts_per_unit: None, t_first: 0.0 }),
    );
    let mut sys = FrictionSystem::with_actuation(
        Box::new(Mass::new(d.m, 0.0).unwrap()),
        Box::new(CoulombViscous::new(d.f, d.f, d.c).unwrap()),
        Treatment::Exact,
        Actuation::Feedback(fb),
    );
    let x = sys.initial_state(&[x0, v0]);
    let opts = Options {
        tol: Tolerance { rtol: 1e-12, atol: 1e-15 },
        sampling: Sampling::Interval(d.ts),
        ..Options::default()
    };
    let sol = Simulator::new(opts).run(&mut sys, 0.0, &x, n as f64 * d.ts);
    assert_eq!(sol.status, Status::Success);
    let late = match sys.actuation() {
        Actuation::Feedback(f) => f.late_samples(),
        _ => unreachable!(),
    };
    (sol.x[0].clone(), sol.x[1].clone(), late)
}

/// A small deterministic generator for random cases (no extra dependency).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

#[test]
fn exact_map_agrees_with_the_general_simulator_on_random_cases() {
    let mut rng = Lcg(12345);
    for case in 0..24 {
        let d = drive(
            rng.range(0.5, 2.0),
            if case % 4 == 0 { 0.0 } else { rng.range(0.0, 1.0) },
            rng.range(0.0, 0.3),
            rng.range(0.5, 20.0),
            if case % 3 == 0 { rng.range(0.0, 1.0) } else { 0.0 },
            rng.range(0.01, 0.3),
            (case % 2) as u8,
        );
        let (x0, v0) = (rng.range(-1.0, 1.0), rng.range(-0.5, 0.5));
        let n = 40;
        let map = d.simulate(x0, v0, n);
        let (xs, vs, late) = general(&d, x0, v0, n);
        assert_eq!(late, 0, "samples must land on their instants");
        assert_eq!(xs.len(), n + 1);
        let scale = map.iter().fold(1.0f64, |m, s| m.max(s.x.abs()).max(s.v.abs()));
        for k in 0..=n {
            let (ex, ev) = ((map[k].x - xs[k]).abs(), (map[k].v - vs[k]).abs());
            assert!(
                ex < 1e-7 * scale && ev < 1e-7 * scale,
                "case {case} {d:?} x0={x0} v0={v0} sample {k}: map ({}, {}) vs sim ({}, {})",
                map[k].x,
                map[k].v,
                xs[k],
                vs[k]
            );
        }
    }
}

#[test]
fn frictionless_map_is_the_matrix_power() {
    for delay in [0u8, 1] {
        let d = drive(1.3, 0.4, 0.0, 3.0, 0.2, 0.15, delay);
        let (p, g) = zoh(&d);
        let mut z = [0.7, -0.2, 0.0];
        let map = d.simulate(z[0], z[1], 30);
        for s in &map[1..] {
            let now = -d.kp * z[0] - d.kd * z[1];
            let u = if delay == 0 { now } else { z[2] };
            z = [p[0][0] * z[0] + p[0][1] * z[1] + g[0] * u, p[1][0] * z[0] + p[1][1] * z[1] + g[1] * u, now];
            assert!(
                (s.x - z[0]).abs() < 1e-12 && (s.v - z[1]).abs() < 1e-12,
                "delay {delay}: {s:?} vs {z:?}"
            );
        }
        // and its growth rate is the spectral radius
        let far = d.simulate(0.7, -0.2, 400);
        let norm = |s: &MapState| s.x.hypot(s.v);
        let rate = (norm(&far[400]) / norm(&far[200])).powf(1.0 / 200.0);
        let rho = spectral_radius(&d);
        assert!((rate - rho).abs() < 2e-2 * rho, "delay {delay}: growth {rate} vs spectral radius {rho}");
    }
}

#[test]
fn undamped_p_control_with_zoh_is_unstable_for_every_gain() {
    for kp in [1e-6, 1e-3, 0.1, 1.0, 10.0, 1e3] {
        for ts in [1e-4, 1e-2, 1.0] {
            let d = drive(1.0, 0.0, 0.0, kp, 0.0, ts, 0);
            let rho = spectral_radius(&d);
            assert!(rho > 1.0, "kp {kp} ts {ts}: rho {rho}");
            let (_, det) = (characteristic(&d)[0], characteristic(&d)[1]);
            assert!((det - (1.0 + kp * ts * ts / 2.0)).abs() < 1e-12 * det);
        }
    }
}

#[test]
fn closed_form_boundaries_match_the_eigenvalue_grid() {
    let (m, c) = (1.0, 1.0);
    let mut checked = 0;
    for i in 0..120 {
        let theta = 0.02 * (300.0f64).powf(i as f64 / 119.0); // 0.02 .. 6
        for j in 0..120 {
            let p = 0.01 * (2000.0f64).powf(j as f64 / 119.0); // 0.01 .. 20
            let d = drive(m, c, 0.0, p * c * c / m, 0.0, theta * m / c, 0);
            let near = [p_neimark_sacker(theta), p_flip(theta)].iter().any(|b| (p / b - 1.0).abs() < 1e-6);
            if near {
                continue;
            }
            assert_eq!(spectral_radius(&d) < 1.0, stable_closed_form(theta, p), "theta {theta} P {p}");
            checked += 1;
        }
    }
    assert!(checked > 14000);
    // both boundaries are active somewhere: NS for small theta, flip for large
    assert!(p_neimark_sacker(1.0) < p_flip(1.0) && p_flip(5.0) < p_neimark_sacker(5.0));
    // small theta: P_NS ≈ 2/theta, i.e. stable iff the effective damping c − kp ts/2 > 0
    let th = 1e-3;
    assert!((p_neimark_sacker(th) * th / 2.0 - 1.0).abs() < 1e-3);
    let d = drive(1.0, 1.0, 0.0, 0.99 * 2.0 / th, 0.0, th, 0);
    assert!(effective_damping(&d) > 0.0 && spectral_radius(&d) < 1.0);
}

#[test]
fn dominant_damping_ratio_tends_to_the_continuous_one() {
    // m s² + (c + kd) s + kp: ζ = (c + kd)/(2 sqrt(kp m)) as ts → 0
    let d = drive(2.0, 0.3, 0.0, 8.0, 0.5, 1e-5, 0);
    let want = (0.3 + 0.5) / (2.0 * (8.0f64 * 2.0).sqrt());
    assert!((dominant_damping_ratio(&d) - want).abs() < 1e-3, "{} vs {want}", dominant_damping_ratio(&d));
}

#[test]
fn refuses_bad_parameters() {
    assert!(drive(0.0, 1.0, 0.0, 1.0, 0.0, 0.1, 0).validate().is_err());
    assert!(drive(1.0, -1.0, 0.0, 1.0, 0.0, 0.1, 0).validate().is_err());
    assert!(drive(1.0, 1.0, 0.0, 1.0, 0.0, f64::NAN, 0).validate().is_err());
    assert!(drive(1.0, 1.0, 0.0, 1.0, 0.0, 0.1, 2).validate().is_err());
}

mod friction {
    use stiction::analysis::sampled_friction::*;
    use stiction::analysis::sampled_map::SampledDrive;
    use stiction::analysis::sampled_stability::{effective_damping, spectral_radius};

    /// Linearly unstable (c − kp ts/2 < 0) sampled P loop with dry friction.
    fn unstable() -> SampledDrive {
        SampledDrive { m: 1.0, c: 0.1, f: 0.05, f_neg: None, kp: 10.0, kd: 0.0, ts: 0.05, delay: 0 }
    }

    #[test]
    fn dry_friction_stabilises_small_amplitudes_of_an_unstable_loop() {
        let d = unstable();
        assert!(spectral_radius(&d) > 1.0 && effective_damping(&d) < 0.0);
        match classify(&d, 0.05, 20000, 100.0) {
            Outcome::Settled { x, .. } => assert!(x.abs() <= d.f / d.kp, "rest {x} outside the dead zone"),
            o => panic!("{o:?}"),
        }
        assert!(matches!(classify(&d, 1.0, 20000, 100.0), Outcome::Diverged { .. }));
        // without friction the same start diverges
        let free = SampledDrive { f: 0.0, ..d };
        assert!(matches!(classify(&free, 0.05, 20000, 100.0), Outcome::Diverged { .. }));
    }

    #[test]
    fn critical_amplitude_separates_settling_from_divergence() {
        let d = unstable();
        let xc = critical_amplitude(&d, 0.006, 2.0, 20000, 100.0, 50).expect("bracket");
        assert!(xc > 0.05 && xc < 1.0, "{xc}");
        assert!(matches!(classify(&d, xc * 0.99, 20000, 100.0), Outcome::Settled { .. }));
        assert!(!matches!(classify(&d, xc * 1.01, 20000, 100.0), Outcome::Settled { .. }));
        // a stable loop has no critical amplitude in the bracket: everything settles
        let stable = SampledDrive { kp: 1.0, ..d };
        assert!(critical_amplitude(&stable, 0.006, 2.0, 20000, 100.0, 30).is_none());
    }

    #[test]
    fn the_decay_into_the_dead_zone_has_a_concave_envelope() {
        let e = envelope(&unstable(), 0.1, 2000);
        assert!(e.peaks.len() > 5, "{:?}", e.peaks);
        assert!(e.concave, "{:?}", e.peaks);
        // a stable linear loop with friction decays convexly (exponential-like), not concave
        let conv = envelope(&SampledDrive { kp: 1.0, c: 0.5, f: 0.001, ..unstable() }, 0.1, 4000);
        assert!(!conv.concave, "{:?}", &conv.peaks[..conv.peaks.len().min(10)]);
    }
}

#[test]
fn dc_motor_under_digital_p_control_is_the_exact_map() {
    // J φ'' + (b + Km²/R) φ' + τC sgn φ' = (Km/R) V_j,  V_j = −kp φ_j.
    use stiction::model::friction::Coulomb;
    use stiction::model::plant::DcMotor;
    let motor = DcMotor::new(4.0, 0.0, 0.02, 1e-5, 1e-6).unwrap();
    let (kp, tau_c, ts) = (10.0, 1.4844e-3, 1e-3);
    for delay in [0usize, 1] {
        let fb = Feedback::new(
            Box::new(Pid::p(kp)),
            Reference::Constant(0.0),
            Actuator::default(),
            Some(Sampler { ts, delay, counts_per_unit: None, t_first: 0.0 }),
        );
        let mut sys = FrictionSystem::with_actuation(
            Box::new(motor.clone()),
            Box::new(Coulomb::new(tau_c, tau_c).unwrap()),
            Treatment::Exact,
            Actuation::Feedback(fb),
        );
        let x = sys.initial_state(&[0.2, 0.0]);
        let opts = Options {
            tol: Tolerance { rtol: 1e-12, atol: 1e-15 },
            sampling: Sampling::Interval(ts),
            ..Options::default()
        };
        let n = 200;
        let sol = Simulator::new(opts).run(&mut sys, 0.0, &x, n as f64 * ts);
        let d = drive(motor.j, motor.damping(), tau_c, kp * motor.km / motor.r, 0.0, ts, delay as u8);
        let map = d.simulate(0.2, 0.0, n);
        for k in 0..=n {
            assert!(
                (sol.x[0][k] - map[k].x).abs() < 1e-9,
                "delay {delay} sample {k}: {} vs {}",
                sol.x[0][k],
                map[k].x
            );
        }
    }
}

#[test]
fn chart_rows_carry_the_dominant_eigenvalue_of_the_closed_form() {
    // m x'' = u, u = -kp x_k held (c = 0): z^2 - (2 - a) z + (1 + a) = 0, a = kp ts^2 / (2 m),
    // so z = 1 - a/2 +- i sqrt((1 + a) - (1 - a/2)^2)
    let src = r#"
        [chart]
        name = "eig"
        kind = "linear"
        [drive]
        m = 2.0
        c = 0.0
        [grid]
        x = { param = "ts", from = 0.01, to = 0.2, n = 4 }
        y = { param = "kp", from = 0.5, to = 20.0, n = 3 }
    "#;
    let chart = stiction::scenario::chart::Chart::parse(src).unwrap();
    let cols = chart.columns();
    let col = |n: &str| cols.iter().position(|c| c == n).unwrap();
    let rows = chart.sweep(None, || {});
    assert_eq!(rows.len(), 12);
    for r in &rows {
        let (ts, kp) = (r[col("ts")], r[col("kp")]);
        let a = kp * ts * ts / (2.0 * 2.0);
        let (re, im) = (1.0 - a / 2.0, ((1.0 + a) - (1.0 - a / 2.0).powi(2)).sqrt());
        assert!((r[col("eig_re")] - re).abs() < 1e-12 && (r[col("eig_im")] - im).abs() < 1e-12, "{r:?}");
        assert!((r[col("spectral_radius")] - re.hypot(im)).abs() < 1e-12);
    }
}

#[test]
fn chart_with_an_x0_axis_rests_at_once_inside_the_dead_zone_and_not_outside() {
    // P control on a unit mass with Coulomb friction F: from rest at x0 the mass never moves
    // while kp |x0| <= F (the static limit holds the held control)
    let src = r#"
        [chart]
        name = "x0"
        kind = "friction"
        [drive]
        m = 1.0
        c = 0.5
        f = 0.1
        kp = 2.0
        [grid]
        x = { param = "x0", from = 0.01, to = 0.2, n = 20 }
        y = { param = "ts", from = 0.01, to = 0.05, n = 2 }
    "#;
    let chart = stiction::scenario::chart::Chart::parse(src).unwrap();
    let cols = chart.columns();
    let col = |n: &str| cols.iter().position(|c| c == n).unwrap();
    for r in chart.sweep(None, || {}) {
        let x0 = r[col("x0")];
        if 2.0 * x0 <= 0.1 {
            assert!(r[col("samples")] == 0.0 && r[col("final")] == x0, "{r:?}");
        } else {
            assert!(r[col("final")] != x0, "moves from {x0}: {r:?}");
        }
    }
    let linear = src.replace("kind = \"friction\"", "kind = \"linear\"");
    let e = stiction::scenario::chart::Chart::parse(&linear).unwrap_err();
    assert!(e.message.contains("x0"), "{e}");
}
