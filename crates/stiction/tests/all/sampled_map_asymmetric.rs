//! The exact sampled map with asymmetric Coulomb friction (the dissertation's Fig. 4.1:
//! `F⁺` forwards, `F⁻` backwards, stuck while `−F⁻ ≤ u ≤ F⁺`) against the general simulator
//! with the `coulomb_asymmetric` model, against the symmetric map about a shifted origin,
//! and against its mirror image.

use stiction::analysis::sampled_friction::{classify, critical_amplitude, Outcome};
use stiction::analysis::sampled_map::{MapState, SampledDrive};
use stiction::model::control::{Actuation, Actuator, Feedback, Pid, Reference, Sampler};
use stiction::model::friction::CoulombAsymmetric;
use stiction::model::plant::FirstOrderDrive;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Status};
use stiction::solve::Tolerance;

fn drive(c: f64, fp: f64, fneg: f64, kp: f64, kd: f64, ts: f64, delay: u8) -> SampledDrive {
    SampledDrive { m: 1.3, c, f: fp, f_neg: Some(fneg), kp, kd, ts, delay }
}

/// The same loop through the general simulator: `m ẍ + c ẋ + F = u_j` as the first-order
/// drive (J = m, D = c) with asymmetric Coulomb friction, static = kinetic levels.
fn general(d: &SampledDrive, x0: f64, v0: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let fb = Feedback::new(
        Box::new(Pid::pd(d.kp, d.kd)),
        Reference::Constant(0.0),
        Actuator::default(),
        Some(Sampler { ts: d.ts, delay: d.delay as usize, counts_per_unit: None, t_first: 0.0 }),
    );
    let fneg = d.f_backward();
    let mut sys = FrictionSystem::with_actuation(
        Box::new(FirstOrderDrive::new(d.m, d.c).unwrap()),
        Box::new(CoulombAsymmetric::from_values(&[d.f, fneg, d.f, fneg]).unwrap()),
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
    (sol.x[0].clone(), sol.x[1].clone())
}

/// Cases over damping, delay, derivative gain and which level is larger.
fn cases() -> Vec<(SampledDrive, f64, f64)> {
    let mut out = Vec::new();
    for (i, &(c, fp, fneg)) in
        [(0.0, 0.05, 0.02), (0.3, 0.02, 0.09), (0.1, 0.2, 0.0), (0.6, 0.0, 0.15)].iter().enumerate()
    {
        for delay in [0u8, 1] {
            let kd = if i % 2 == 0 { 0.0 } else { 0.4 };
            let d = drive(c, fp, fneg, 6.0 + i as f64, kd, 0.04 + 0.02 * i as f64, delay);
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            out.push((d, 0.03 * (i + 1) as f64 * sign, 0.05 * (1.0 - i as f64)));
        }
    }
    out
}

#[test]
fn asymmetric_map_agrees_with_the_general_simulator() {
    let mut sticking = 0;
    for (d, x0, v0) in cases() {
        let n = 200;
        let map = d.simulate(x0, v0, n);
        let (xs, vs) = general(&d, x0, v0, n);
        let scale = map.iter().fold(1.0f64, |m, s| m.max(s.x.abs()).max(s.v.abs()));
        let mut sticks = 0;
        for k in 0..=n {
            sticks += usize::from(map[k].v == 0.0);
            let (ex, ev) = ((map[k].x - xs[k]).abs(), (map[k].v - vs[k]).abs());
            assert!(
                ex < 1e-7 * scale && ev < 1e-7 * scale,
                "{d:?} sample {k}: map ({}, {}) vs sim ({}, {})",
                map[k].x,
                map[k].v,
                xs[k],
                vs[k]
            );
        }
        sticking += usize::from(sticks > 0);
    }
    assert!(sticking >= 4, "half the runs must stick to test the bounds: {sticking} of 8 do");
}

/// `F(v) = h sgn v + δ` with `h = (F⁺ + F⁻)/2`, `δ = (F⁺ − F⁻)/2`, and the stick condition
/// `−F⁻ ≤ u ≤ F⁺` is `|u − δ| ≤ h`: under P/PD control (`kp > 0`) the constant `δ` moves the
/// origin to `x* = −δ/kp` and the asymmetric loop is the symmetric loop of level `h` about
/// it, sample for sample.
#[test]
fn asymmetric_loop_is_the_symmetric_loop_of_the_mean_level_about_a_shifted_origin() {
    for (d, x0, v0) in cases() {
        let (fp, fneg) = (d.f, d.f_backward());
        let (h, delta) = (0.5 * (fp + fneg), 0.5 * (fp - fneg));
        let xs = -delta / d.kp;
        let sym = SampledDrive { f: h, f_neg: None, ..d };
        let n = 400;
        let a = d.simulate(x0, v0, n);
        // the force before the first sample (delay 1) is 0, i.e. −δ in the shifted frame
        let mut st = MapState { x: x0 - xs, v: v0, pending: -delta };
        let mut s = vec![st];
        sym.iterate(&mut st, n, |_, q, _| {
            s.push(q);
            true
        });
        let scale = a.iter().fold(1.0f64, |m, q| m.max(q.x.abs()).max(q.v.abs()).max(q.pending.abs()));
        for k in 0..=n {
            let pend = if d.delay == 0 { 0.0 } else { a[k].pending - delta - s[k].pending };
            assert!(
                (a[k].x - (s[k].x + xs)).abs() < 1e-12 * scale
                    && (a[k].v - s[k].v).abs() < 1e-12 * scale
                    && pend.abs() < 1e-12 * scale,
                "{d:?} sample {k}: {:?} vs {:?} + {xs}",
                a[k],
                s[k]
            );
        }
        // so the two critical amplitudes from rest differ by (F⁺ − F⁻)/kp = 2|x*|
        if d.delay == 0 && d.kd == 0.0 && d.c == 0.0 {
            let up = critical_amplitude(&d, 1e-4, 10.0, 4000, 100.0, 40).unwrap();
            let down = critical_amplitude(
                &SampledDrive { f: fneg, f_neg: Some(fp), ..d },
                1e-4,
                10.0,
                4000,
                100.0,
                40,
            )
            .unwrap();
            assert!((down - up - 2.0 * delta / d.kp).abs() < 1e-9, "{up} {down}");
        }
    }
}

#[test]
fn mirrored_levels_give_the_mirrored_run_bit_for_bit() {
    for (d, x0, v0) in cases() {
        let m = SampledDrive { f: d.f_backward(), f_neg: Some(d.f), ..d };
        let a = d.simulate(x0, v0, 300);
        let b = m.simulate(-x0, -v0, 300);
        for (p, q) in a.iter().zip(&b) {
            assert!(p.x == -q.x && p.v == -q.v, "{d:?}: {p:?} vs {q:?}");
        }
    }
}

#[test]
fn equal_levels_are_the_symmetric_map_and_rest_lies_in_the_asymmetric_band() {
    let (d, x0, v0) = cases()[0];
    let same = SampledDrive { f_neg: Some(d.f), ..d };
    let plain = SampledDrive { f_neg: None, ..d };
    assert_eq!(same.simulate(x0, v0, 500), plain.simulate(x0, v0, 500));
    // a start from rest inside the band [−F⁺/kp, F⁻/kp] never moves; just outside it slides
    let (lo, hi) = d.rest_band();
    assert!((lo + d.f / d.kp).abs() < 1e-15 && (hi - d.f_backward() / d.kp).abs() < 1e-15);
    for (x, moves) in [(0.999 * lo, false), (0.999 * hi, false), (1.001 * lo, true), (1.001 * hi, true)] {
        let mut s = MapState { x, v: 0.0, pending: 0.0 };
        let i = d.step(&mut s);
        assert_eq!(i.stuck, !moves, "x = {x}");
        if moves {
            // closed form from rest, c = 0: x1 = x + (u − F(sgn u)) ts²/2m
            let u = -d.kp * x;
            let f = if u > 0.0 { d.f } else { -d.f_backward() };
            let x1 = x + (u - f) * d.ts * d.ts / (2.0 * d.m);
            assert!((s.x - x1).abs() < 1e-16, "{} vs {x1}", s.x);
        }
    }
    // every settled run rests inside the band, and both signs of start settle somewhere
    for x0 in [-0.04, -0.02, 0.02, 0.04] {
        match classify(&d, x0, 4000, 100.0) {
            Outcome::Settled { x, .. } => assert!(x >= lo && x <= hi, "{x0}: rests at {x}"),
            o => panic!("{x0}: {o:?}"),
        }
    }
}

#[test]
fn a_negative_backward_level_is_refused_by_name() {
    let d = SampledDrive { f_neg: Some(-0.1), ..cases()[0].0 };
    let e = d.validate().unwrap_err().to_string();
    assert!(e.contains("f_neg") && e.contains("-0.1"), "{e}");
}
