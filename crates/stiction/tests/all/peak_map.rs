//! The peak-to-peak map with the virtual sampling time (`analysis::peak_map`) against the
//! exact sampled map, its bisected critical amplitude, and the unstable periodic orbit found
//! by shooting on a stroboscopic section of the general simulator.

use std::f64::consts::PI;
use stiction::analysis::peak_map::{peak_map, virtual_sampling};
use stiction::analysis::sampled_friction::critical_amplitude;
use stiction::analysis::sampled_map::{MapState, SampledDrive};
use stiction::analysis::shooting::{shoot, ShootingOptions, Stroboscopic};
use stiction::core::OdeSystem;
use stiction::model::control::{Actuation, Actuator, Feedback, Pid, Reference, Sampler};
use stiction::model::friction::CoulombViscous;
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::Options;
use stiction::solve::Tolerance;

/// The chart x0_v0_friction's drive (linearly unstable: c − kp ts/2 = −0.15 N·s/m), its
/// undamped twin, and a PD drive.
fn drives() -> Vec<SampledDrive> {
    let d = SampledDrive { m: 1.0, c: 0.1, f: 0.05, f_neg: None, kp: 10.0, kd: 0.0, ts: 0.05, delay: 0 };
    vec![d, SampledDrive { c: 0.0, ..d }, SampledDrive { c: 0.2, kd: 0.05, ts: 0.08, ..d }]
}

#[test]
fn at_the_virtual_sampling_time_a_half_vibration_is_minus_rho_to_the_n() {
    for d in drives() {
        let (v, pm) = virtual_sampling(&d).unwrap();
        let n = pm.half_steps as usize;
        assert_eq!(pm.half_steps, (PI / peak_map(&d).unwrap().theta).round());
        assert!((n as f64 * pm.theta - PI).abs() < 1e-12, "{d:?}: n theta = {}", n as f64 * pm.theta);
        assert!((v.ts - d.ts).abs() < 0.1 * d.ts, "tv {} near ts {}", v.ts, d.ts);
        // frictionless: n steps of the one-step matrix are −ρ^n times the identity
        let free = SampledDrive { f: 0.0, ..v };
        for z0 in [(1.0, 0.0), (0.0, 1.0), (0.3, -0.7)] {
            let z = free.simulate(z0.0, z0.1, n)[n];
            let r = pm.rho.powi(n as i32);
            assert!(
                (z.x + r * z0.0).abs() < 1e-11 && (z.v + r * z0.1).abs() < 1e-11,
                "{d:?}: {z:?} vs -{r} {z0:?}"
            );
        }
    }
}

#[test]
fn the_exact_map_at_tv_follows_the_peak_to_peak_map_and_its_fixed_point_is_the_critical_amplitude() {
    for d in drives().into_iter().filter(|d| peak_map(d).unwrap().q > 1.0) {
        let (v, pm) = virtual_sampling(&d).unwrap();
        let n = pm.half_steps as usize;
        let xs = pm.critical.unwrap();
        // peaks of the exact map every n samples, at rest, against the iterated peak map
        for x0 in [0.5 * xs, 0.9 * xs, 1.1 * xs] {
            let run = v.simulate(x0, 0.0, 12 * n);
            let mut want = Some(x0);
            let mut stuck = false;
            for k in 1..=12 {
                let s: MapState = run[k * n];
                match want.and_then(|p| pm.next_peak(p)) {
                    Some(p) => {
                        assert!(s.v.abs() < 1e-12 * xs / v.ts, "{d:?} x0 {x0}, peak {k}: v = {}", s.v);
                        assert!((s.x - p).abs() < 1e-10 * xs, "{d:?} x0 {x0}, peak {k}: {} vs {p}", s.x);
                        want = Some(p);
                    }
                    // inside the dead zone the map sticks for good, where the last peak was
                    None => {
                        let last = want.take().unwrap_or(s.x);
                        assert!(s.v == 0.0 && (s.x - last).abs() < 1e-10 * xs, "{d:?}: {s:?} vs {last}");
                        assert!(s.x.abs() <= pm.dead_zone, "{d:?}: {s:?}");
                        stuck = true;
                    }
                }
            }
            // below X* the peaks decay (into the dead zone, from half of it, within the
            // twelve), above it they grow
            if x0 < xs {
                assert!(stuck || want.unwrap().abs() < x0, "{d:?}: decays from {x0}");
                assert!(stuck || x0 > 0.6 * xs, "{d:?}: sticks from {x0}");
            } else {
                assert!(!stuck && want.unwrap().abs() > x0, "{d:?}: grows from {x0}");
            }
        }
        // the exact map's critical amplitude from rest, by bisection, is X*
        let crit = critical_amplitude(&v, 0.5 * xs, 2.0 * xs, 200_000, 100.0, 60).unwrap();
        assert!((crit - xs).abs() < 1e-9 * xs, "{d:?}: bisection {crit} vs X* {xs}");
    }
}

#[test]
fn shooting_the_general_simulator_finds_the_unstable_cycle_at_x_star() {
    let d = drives()[0];
    let (v, pm) = virtual_sampling(&d).unwrap();
    let n = pm.half_steps as usize;
    let xs = pm.critical.unwrap();
    let make = move || {
        let fb = Feedback::new(
            Box::new(Pid::pd(v.kp, v.kd)),
            Reference::Constant(0.0),
            Actuator::default(),
            Some(Sampler { ts: v.ts, delay: 0, counts_per_unit: None, t_first: 0.0 }),
        );
        let sys = FrictionSystem::with_actuation(
            Box::new(Mass::new(v.m, 0.0).unwrap()),
            Box::new(CoulombViscous::new(v.f, v.f, v.c).unwrap()),
            Treatment::Exact,
            Actuation::Feedback(fb),
        );
        Ok(Box::new(sys) as Box<dyn OdeSystem + Send>)
    };
    let y0 = {
        let sys = make().unwrap();
        let mut y = vec![0.0; sys.dim()];
        y[0] = 1.05 * xs;
        y[1] = 0.02;
        y
    };
    let strobe = Stroboscopic {
        make,
        period: 2.0 * n as f64 * v.ts,
        options: Options { tol: Tolerance { rtol: 1e-12, atol: 1e-15 }, ..Options::default() },
        t0: 0.0,
    };
    let c = shoot(&strobe, &y0, ShootingOptions { max_iter: 10, tol: 1e-8, fd_step: 1e-5 }).unwrap();
    assert!(c.converged, "{c:?}");
    // the peak is X*; the velocity there is only weakly fixed (the map is nearly neutral across
    // the rest line: a reversal just before the sample instead of on it), small against the
    // cycle's peak velocity ~ ω X* = 0.43 m/s
    assert!((c.y[0] - xs).abs() < 1e-9 * xs && c.y[1].abs() < 1e-3, "{:?} vs X* {xs}", c.y);
    // the unstable multiplier is the peak map's q² per 2n samples; the other about 1
    let q2 = pm.q * pm.q;
    let (m0, m1) = (c.multipliers[0], c.multipliers[1]);
    assert!((m0.0 - q2).abs() < 1e-4 * q2 && m0.1 == 0.0, "{:?} vs q^2 = {q2}", c.multipliers);
    assert!((m1.0 - 1.0).abs() < 1e-2 && m1.1 == 0.0, "{:?}", c.multipliers);
}

#[test]
fn at_the_real_sampling_time_the_quasi_analytic_amplitude_is_near_the_exact_one() {
    // the peaks fall between samples: the exact critical amplitude lies just above X*(q = ρ^{π/ϑ})
    let base = drives();
    let mut cases: Vec<SampledDrive> =
        base.iter().copied().filter(|d| peak_map(d).unwrap().q > 1.0).collect();
    cases.extend([0.03, 0.07, 0.1, 0.15, 0.2].map(|ts| SampledDrive { ts, ..base[0] }));
    for d in cases {
        let pm = peak_map(&d).unwrap();
        let xs = pm.critical.unwrap();
        let crit = critical_amplitude(&d, 0.3 * xs, 3.0 * xs, 200_000, 100.0, 50).unwrap();
        let rel = (crit - xs) / xs;
        // measured: +3e-6 at 20 samples per half vibration, +2e-4 at 7, always above
        assert!(rel > -1e-9 && rel < 1e-3, "{d:?}: exact {crit} vs quasi-analytic {xs}: {rel:+.3e}");
    }
}

#[test]
fn unsupported_drives_are_refused_with_the_reason() {
    let d = drives()[0];
    assert!(peak_map(&SampledDrive { delay: 1, ..d }).unwrap_err().contains("delay"));
    assert!(peak_map(&SampledDrive { f_neg: Some(0.01), ..d }).unwrap_err().contains("symmetric"));
    assert!(peak_map(&SampledDrive { kp: 0.0, ..d }).unwrap_err().contains("kp"));
    // overdamped: no vibration, no peaks
    assert!(peak_map(&SampledDrive { c: 50.0, ..d }).unwrap_err().contains("real eigenvalues"));
}
