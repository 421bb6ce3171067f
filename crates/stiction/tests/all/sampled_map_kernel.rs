//! The fast sample loop of the exact map (`SampledDrive::iterate`: branches hoisted, constants
//! precomputed, zero test without a division) against a plain textbook transcription of the
//! same closed form written here (divisions, a loop over pieces, `signum`), and the one-pass
//! classification with its envelope against the two separate passes.

use proptest::prelude::*;
use stiction::analysis::sampled_friction::{classify, classify_with_envelope, envelope};
use stiction::analysis::sampled_map::{MapState, SampledDrive};

/// One interval of `m ẍ + c ẋ + F sgn ẋ = u`, written as in the dissertation: pieces between
/// velocity zeros, the zero time by division and logarithm.
fn textbook_interval(d: &SampledDrive, mut x: f64, mut v: f64, u: f64) -> (f64, f64, bool) {
    let mut rem = d.ts;
    let motion = |x: f64, v: f64, a: f64, t: f64| {
        if d.c > 0.0 {
            let vinf = a / d.c;
            let one_minus_e = -(-d.c / d.m * t).exp_m1();
            (x + vinf * t + (v - vinf) * one_minus_e * d.m / d.c, vinf + (v - vinf) * (1.0 - one_minus_e))
        } else {
            (x + v * t + a * t * t / (2.0 * d.m), v + a * t / d.m)
        }
    };
    while rem > 0.0 {
        let s = if v == 0.0 {
            if u.abs() <= d.f {
                return (x, 0.0, true);
            }
            u.signum()
        } else {
            v.signum()
        };
        let a = u - d.f * s;
        let tz = if v * a < 0.0 {
            if d.c > 0.0 {
                d.m / d.c * (1.0 - d.c * v / a).ln()
            } else {
                -d.m * v / a
            }
        } else {
            f64::INFINITY
        };
        if tz < rem {
            x = motion(x, v, a, tz).0;
            v = 0.0;
            rem -= tz;
        } else {
            let (xn, vn) = motion(x, v, a, rem);
            return (xn, vn, false);
        }
    }
    (x, v, v == 0.0)
}

fn textbook_run(d: &SampledDrive, x0: f64, v0: f64, n: usize) -> Vec<(f64, f64)> {
    let (mut x, mut v, mut pending) = (x0, v0, 0.0);
    let mut out = vec![(x, v)];
    for _ in 0..n {
        let now = -d.kp * x - d.kd * v;
        let u = if d.delay == 0 { now } else { std::mem::replace(&mut pending, now) };
        (x, v, _) = textbook_interval(d, x, v, u);
        out.push((x, v));
    }
    out
}

fn drives() -> impl Strategy<Value = (SampledDrive, f64, f64)> {
    (
        0.1f64..10.0,
        prop_oneof![Just(0.0), 0.0f64..2.0],
        prop_oneof![Just(0.0), 1e-4f64..0.5],
        0.0f64..40.0,
        prop_oneof![Just(0.0), 0.0f64..3.0],
        1e-3f64..0.2,
        0u8..2,
        -1.0f64..1.0,
        prop_oneof![Just(0.0), -1.0f64..1.0],
    )
        .prop_map(|(m, c, f, kp, kd, ts, delay, x0, v0)| {
            (SampledDrive { m, c, f, f_neg: None, kp, kd, ts, delay }, x0, v0)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// One interval of the fast kernel is the textbook interval to rounding, from any state
    /// under any held force.
    #[test]
    fn one_interval_is_the_textbook_interval((d, x0, v0) in drives(), u in -2.0f64..2.0) {
        let (x, v, info) = d.interval(x0, v0, u);
        let (xt, vt, stuck) = textbook_interval(&d, x0, v0, u);
        let scale = x0.abs() + (v0.abs() + (u.abs() + d.f) * d.ts / d.m) * d.ts + 1e-12;
        // the textbook form cancels (a/c) t against (a/c)(1 − e^{−λt})/λ: its own rounding
        let cancel = if d.c > 0.0 { 8.0 * f64::EPSILON * ((u.abs() + d.f) / d.c + v0.abs()) * d.ts } else { 0.0 };
        prop_assert!((x - xt).abs() <= 1e-13 * scale + cancel, "x {} vs {}", x, xt);
        let cancel_v = if d.c > 0.0 { 8.0 * f64::EPSILON * (u.abs() + d.f) / d.c } else { 0.0 };
        prop_assert!((v - vt).abs() <= 1e-13 * (v0.abs() + (u.abs() + d.f) * d.ts / d.m) + cancel_v, "v {} vs {}", v, vt);
        prop_assert_eq!(info.stuck, stuck);
    }

    /// The fast loop is the textbook map to rounding over 30 samples (relative 1e-9 of the
    /// run's scale: loops may be unstable and amplify the rounding differences).
    #[test]
    fn the_fast_loop_is_the_textbook_map((d, x0, v0) in drives()) {
        let fast = d.simulate(x0, v0, 30);
        let slow = textbook_run(&d, x0, v0, 30);
        let scale = slow.iter().fold(x0.abs().max(1e-3), |s, p| s.max(p.0.abs()));
        prop_assume!(scale < 1e6);
        // the textbook's cancellation (see above), over the largest force the loop applies
        let fmax = d.kp * scale + d.kd * slow.iter().fold(0.0f64, |s, p| s.max(p.1.abs())) + d.f;
        let scale = if d.c > 0.0 { scale.max(fmax / d.c * d.ts * 1e3) } else { scale };
        for (k, (a, b)) in fast.iter().zip(&slow).enumerate() {
            prop_assert!((a.x - b.0).abs() <= 1e-9 * scale, "sample {k}: x {} vs {}", a.x, b.0);
            prop_assert_eq!(a.v == 0.0, b.1 == 0.0, "sample {}: stuck differs ({} vs {})", k, a.v, b.1);
        }
    }

    /// The sample loop (runs forwards, backwards and at rest, each in its own loop) is,
    /// bit for bit, one `interval` after another under the loop's force law, the flags of
    /// each interval and an early stop included; asymmetric levels too.
    #[test]
    fn the_loop_is_one_interval_after_another(
        (d, x0, v0) in drives(),
        backward in prop_oneof![Just(None), (0.0f64..0.5).prop_map(Some)],
        stop in 0usize..200,
        negative_zero in any::<bool>(),
    ) {
        let d = SampledDrive { f_neg: backward, ..d };
        // a start at rest may carry −0 (the loops and `interval` must agree on it too)
        let v0 = if v0 == 0.0 && negative_zero { -0.0 } else { v0 };
        let (n, mut s) = (200, MapState { x: x0, v: v0, pending: 0.0 });
        let mut seen = Vec::new();
        let taken = d.iterate(&mut s, n, |k, st, info| {
            seen.push((k, st, info));
            k != stop
        });
        prop_assert_eq!(taken, stop + 1);
        prop_assert_eq!(seen.len(), stop + 1);
        let mut r = MapState { x: x0, v: v0, pending: 0.0 };
        for (k, st, info) in &seen {
            // the loop's force law (with kd = 0 no `− 0·v` term, which could flip a zero's sign)
            let now = if d.kd != 0.0 { d.control(r.x, r.v) } else { -d.kp * r.x };
            let u = if d.delay == 1 { std::mem::replace(&mut r.pending, now) } else { now };
            let (x, v, want) = d.interval(r.x, r.v, u);
            (r.x, r.v) = (x, v);
            prop_assert_eq!(info, &want, "sample {}", k);
            prop_assert!(st.x.to_bits() == r.x.to_bits() && st.v.to_bits() == r.v.to_bits()
                && st.pending.to_bits() == r.pending.to_bits(), "sample {}: {:?} vs {:?}", k, st, r);
        }
        prop_assert_eq!(s, r);
    }

    /// One pass gives what classify and envelope give in two.
    #[test]
    fn classify_with_envelope_is_classify_and_envelope((d, x0, _v0) in drives()) {
        let (o, concave) = classify_with_envelope(&d, x0, 3000, 1e3);
        prop_assert_eq!(o, classify(&d, x0, 3000, 1e3));
        let expected = match o {
            stiction::analysis::sampled_friction::Outcome::Settled { samples, .. } if samples > 0 => {
                let e = envelope(&d, x0, samples);
                (e.peaks.len() >= 3).then_some(e.concave)
            }
            _ => None,
        };
        prop_assert_eq!(concave, expected);
    }
}

/// A velocity zero a hair before the end of the interval is still found (the division-free
/// pre-test keeps a margin): the mass stops, and sticks, exactly as the textbook map says.
#[test]
fn a_zero_just_inside_the_interval_is_not_missed() {
    for c in [0.0, 0.3] {
        let d = SampledDrive { m: 2.0, c, f: 0.5, f_neg: None, kp: 0.0, kd: 0.0, ts: 0.01, delay: 0 };
        // u = 0: deceleration by F (+ c v); pick v0 so that the zero lands at ts (1 − δ)
        for delta in [1e-6, 1e-10, 1e-13, 0.0, -1e-13, -1e-10] {
            let t = d.ts * (1.0 - delta);
            let v0 = if c > 0.0 { d.f / c * ((c / d.m * t).exp() - 1.0) } else { d.f * t / d.m };
            let mut s = MapState { x: 0.0, v: v0, pending: 0.0 };
            let info = d.step(&mut s);
            let (x, v, stuck) = textbook_interval(&d, 0.0, v0, 0.0);
            assert_eq!(info.stuck, stuck, "c {c}, δ {delta}: stuck {} vs {stuck}", info.stuck);
            assert_eq!(s.v == 0.0, v == 0.0, "c {c}, δ {delta}: v {} vs {v}", s.v);
            assert!((s.x - x).abs() <= 1e-15, "c {c}, δ {delta}: x {} vs {x}", s.x);
        }
    }
}

/// Stepping one sample at a time and the hoisted loop give bit-identical states.
#[test]
fn step_and_iterate_are_bit_identical() {
    let d = SampledDrive { m: 1.3, c: 0.2, f: 0.07, f_neg: None, kp: 9.0, kd: 0.4, ts: 0.03, delay: 1 };
    let mut a = MapState { x: 0.8, v: -0.1, pending: 0.0 };
    let mut b = a;
    let mut seen = Vec::new();
    d.iterate(&mut b, 500, |_, s, _| {
        seen.push(s);
        true
    });
    for s in &seen {
        d.step(&mut a);
        assert_eq!(a, *s);
    }
    assert_eq!(a, b);
}

/// From rest under a constant force with light damping (λ ts from 1e-9 to 1, where the alternating series itself stays exact), one interval
/// against the Taylor series of the exact motion, `x = Σ_{k≥2} (a/m)(−λ)^{k−2} t^k / k!`,
/// summed to convergence: relative 1e-14, where the textbook form's cancellation loses
/// log10(1/λts) digits.
#[test]
fn light_damping_keeps_every_digit() {
    for lam_t in [1e-9, 1e-6, 1e-3, 0.05, 0.099, 0.101, 0.5, 1.0] {
        let (m, ts, u) = (0.7, 0.01, 1.3);
        let c = lam_t / ts * m;
        let d = SampledDrive { m, c, f: 0.0, f_neg: None, kp: 0.0, kd: 0.0, ts, delay: 0 };
        let (x, v, _) = d.interval(0.0, 0.0, u);
        // v = (a/m) t Σ_{k≥1} (−λt)^{k−1}/k!
        let (mut term, mut vs, mut k): (f64, f64, f64) = (u / m * ts, 0.0, 1.0);
        while term.abs() > 1e-20 * vs.abs() || k < 3.0 {
            vs += term;
            k += 1.0;
            term *= -lam_t / k;
        }
        assert!((v - vs).abs() <= 1e-14 * vs, "λts {lam_t}: v {v} vs {vs}");
        let (mut term, mut series, mut k): (f64, f64, f64) = (u / m * ts * ts / 2.0, 0.0, 2.0);
        while term.abs() > 1e-20 * series.abs() || k < 4.0 {
            series += term;
            k += 1.0;
            term *= -lam_t / k;
        }
        assert!((x - series).abs() <= 1e-14 * series, "λts {lam_t}: {x} vs {series}");
    }
}
