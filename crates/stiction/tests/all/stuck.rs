//! `[analysis.stuck]` against a closed form: a unit mass with Coulomb friction (Fc 0.8 N,
//! Fs 1 N) under a held force 0.5 N (stuck), 2 N from t = 2 s (slides, a = 1.2 m/s²), 0 from
//! t = 3 s (decelerates at 0.8 m/s², v(3) = 1.2 m/s): it sticks again at t = 4.5 s at
//! x = 0.6 + 1.2·1.5 − 0.4·1.5² = 1.5 m and stays (|u| = 0 < Fs) until t_end = 6 s.

use stiction::analyses::StuckResult;
use stiction::Experiment;

#[test]
fn stuck_intervals_match_the_closed_form() {
    let d = std::env::temp_dir().join(format!("stiction-stuck-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("u.csv"), "t,u\n0,0.5\n2,2.0\n3,0.0\n").unwrap();
    let exp = r#"
[experiment]
name = "stuck"
t_end = 6.0
[plant]
type = "mass"
m = 1.0
[friction]
model = "coulomb"
fc = 0.8
fs = 1.0
[input]
type = "data"
file = "u.csv"
column = "u"
interpolation = "zoh"
[solver]
rtol = 1e-10
atol = 1e-12
[analysis.stuck]
"#;
    std::fs::write(d.join("stuck.toml"), exp).unwrap();
    let r = Experiment::from_file(d.join("stuck.toml")).unwrap().run().unwrap();
    assert!(r.status.is_success());
    let s = r.analysis.get::<StuckResult>().expect("stuck result");
    assert_eq!(s.count, 2, "{s:?}");
    assert!(s.starts_stuck && s.ends_stuck);
    let want = [[0.0, 2.0], [4.5, 6.0]];
    for (got, want) in s.intervals.iter().zip(want) {
        assert!((got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9, "{got:?} vs {want:?}");
    }
    assert!(
        (s.total_s - 3.5).abs() < 1e-9
            && (s.longest_s - 2.0).abs() < 1e-9
            && (s.fraction - 3.5 / 6.0).abs() < 1e-9
    );
    assert!((s.final_x - 1.5).abs() < 1e-9, "{}", s.final_x);
    // min_duration drops the shorter interval
    let r = Experiment::from_file(d.join("stuck.toml"))
        .unwrap()
        .with("analysis.stuck.min_duration", 1.8)
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(r.analysis.get::<StuckResult>().unwrap().count, 1);
    // a model without true stick is refused by name
    let e = Experiment::from_file(d.join("stuck.toml"))
        .unwrap()
        .with("friction", toml::Value::Table(toml::from_str("model = \"lugre\"").unwrap()))
        .unwrap()
        .run()
        .unwrap_err();
    assert!(e.to_string().contains("no true stick"), "{e}");
}

/// PID + Coulomb (Ruderman 2022): the rest errors shrink by a constant ratio, and each rest
/// position equals the first velocity zero of the linear slip dynamics, solved here by the
/// matrix exponential from the break-away state (an integration independent of the
/// simulator's).
#[test]
fn pid_with_coulomb_friction_rests_with_a_constant_error_ratio() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/pid_coulomb_stick_slip.toml");
    let r = Experiment::from_file(path)
        .and_then(|e| e.with("analysis.stuck.min_duration", 0.0))
        .and_then(|e| e.with("output.plots", toml::Value::Array(vec![])))
        .unwrap()
        .run()
        .unwrap();
    let s = r.analysis.get::<StuckResult>().unwrap();
    let q = &s.rest_error_ratios;
    assert!(s.count >= 8 && q.len() == s.count - 1, "{s:?}");
    // from the second rest on (the first starts from rest without wind-up) the ratio is one
    // number, to the accuracy the rest errors have (the run's atol 1e-13, over errors that
    // shrink tenfold per rest: 1e-12 absolute on a rest position is generous)
    for k in 2..5 {
        let tol = 1e-12 / (1.0 - s.rest_x[k + 1]).abs();
        assert!((q[k] / q[1] - 1.0).abs() < tol, "ratio {k}: {} vs {} (tol {tol:e})", q[k], q[1]);
    }
    assert!(q[1] > 0.0 && q[1] < 1.0, "{}", q[1]);

    // the slip phase is linear in z = (e, v, I), e = r - x, with the friction force constant:
    // e' = -v, m v' = kp e + ki I - kd v - Fc sgn v, I' = e
    let (m, kp, ki, kd, fc, target) = (1.0, 4.0, 2.0, 1.0, 0.5, 1.0);
    for k in 1..4 {
        let e0 = target - s.rest_x[k];
        let sgn = e0.signum();
        // break-away: the integral has wound up until |kp e + ki I| reaches Fc
        let i0 = (sgn * fc - kp * e0) / ki;
        let mut a = nalgebra::Matrix4::<f64>::zeros();
        a[(0, 1)] = -1.0;
        a[(1, 0)] = kp / m;
        a[(1, 1)] = -kd / m;
        a[(1, 2)] = ki / m;
        a[(1, 3)] = -sgn * fc / m; // the constant force, through the augmented state 1
        a[(2, 0)] = 1.0;
        let z = |t: f64| (a * t).exp() * nalgebra::Vector4::new(e0, 0.0, i0, 1.0);
        // the first velocity zero after break-away: scan, then bisect
        let (mut lo, mut hi) = (1e-9, 1e-9);
        while z(hi)[1] * sgn > 0.0 || hi == 1e-9 {
            lo = hi;
            hi += 0.01;
            assert!(hi < 50.0, "no velocity zero");
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if z(mid)[1] * sgn > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let x_next = target - z(0.5 * (lo + hi))[0];
        assert!(
            (x_next - s.rest_x[k + 1]).abs() < 1e-9,
            "rest {}: matrix exponential {x_next} vs simulator {}",
            k + 1,
            s.rest_x[k + 1]
        );
    }
}

/// The shipped convergence-ratio study evaluates the same ratio at the shipped gains, and
/// finds overshooting rests (q < 0) at high integral gain.
#[test]
fn the_convergence_ratio_study_maps_the_ratio() {
    use stiction::experiment::study::{Metric, Study};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../studies/pid_coulomb_ratio.toml");
    let study = Study::load(std::path::Path::new(path)).unwrap();
    let at = |kp: f64, ki: f64| {
        let i = study
            .points
            .iter()
            .position(|p| (p[0] - kp).abs() < 1e-12 && (p[1] - ki).abs() < 1e-12)
            .expect("a grid point");
        match study.evaluate(i).metrics[0] {
            Metric::Num(q) => q,
            ref m => panic!("{m:?}"),
        }
    };
    // Kp 4, Ki 2, Kd 1 are the shipped experiment's gains: 0.10483218785 (the test above)
    let q = at(4.0, 2.0);
    assert!((q - 0.104_832_187_85).abs() < 1e-9, "{q}");
    let q = at(5.0, 4.0);
    assert!(q < 0.0 && q > -1.0, "an overshooting loop alternates sides: {q}");
}
