//! Static-mode identification against closed forms, the coverage of its confidence
//! intervals, and refusal of malformed data files.

use crate::common;

use stiction::identify::Fit;

/// A deterministic normal generator (SplitMix64 + Box–Muller).
struct Normal(u64);
impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u1, u2) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-identify-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write `(t, v, f)` as CSV and fit `model_toml` to it in static mode.
fn fit_static(name: &str, v: &[f64], f: &[f64], model_toml: &str) -> stiction::identify::FitReport {
    let t: Vec<f64> = (0..v.len()).map(|i| i as f64).collect();
    let d =
        common::csv_case(&format!("identify-{name}"), "pairs.csv", &["time", "vel", "force"], &[&t, v, f]);
    let src = format!(
        r#"
        [fit]
        name = "{name}"
        mode = "static"
        [data]
        file = "pairs.csv"
        columns = {{ t = "time", v = "vel", f = "force" }}
        fit = [0.0, 1e9]
        {model_toml}
        "#
    );
    Fit::from_toml(&src, &d).unwrap().run(&mut |_, _| {}).unwrap()
}

fn velocities() -> Vec<f64> {
    (0..80).map(|k| (if k % 2 == 0 { 1.0 } else { -1.0 }) * 1e-4 * 1.12f64.powi(k / 2)).collect()
}

#[test]
fn coulomb_viscous_is_the_linear_least_squares_solution() {
    let v = velocities();
    // noise-free: exact
    let f: Vec<f64> = v.iter().map(|v| 0.8 * v.signum() + 3.0 * v).collect();
    let model = r#"
        [[model]]
        label = "cv"
        friction = { model = "coulomb_viscous", fc = 0.5, fs = 2.0, sigma2 = 1.0 }
    "#;
    let r = fit_static("cv_exact", &v, &f, model);
    let m = &r.models[0];
    let paths: Vec<&str> = m.parameters.iter().map(|p| p.path.as_str()).collect();
    assert_eq!(paths, ["friction.fc", "friction.sigma2"], "fs does not enter the steady curve");
    assert!(
        (m.parameters[0].value - 0.8).abs() < 1e-10 && (m.parameters[1].value - 3.0).abs() < 1e-9,
        "{:?}",
        m.parameters
    );
    // noisy: equals the normal-equation solution of [sgn v, v] θ = F, written out here
    let mut g = Normal(7);
    let fn_: Vec<f64> = f.iter().map(|f| f + 0.02 * g.sample()).collect();
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (v, f) in v.iter().zip(&fn_) {
        let s = v.signum();
        a11 += s * s;
        a12 += s * v;
        a22 += v * v;
        b1 += s * f;
        b2 += v * f;
    }
    let det = a11 * a22 - a12 * a12;
    let (fc, s2) = ((b1 * a22 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det);
    let r = fit_static("cv_noisy", &v, &fn_, model);
    let p = &r.models[0].parameters;
    assert!(
        (p[0].value - fc).abs() < 1e-9 * fc.abs() && (p[1].value - s2).abs() < 1e-7 * s2.abs(),
        "{p:?} vs {fc} {s2}"
    );
}

const STRIBECK: &str = r#"
    [[model]]
    label = "stribeck"
    friction = { model = "stribeck", fc = 0.7, fs = 1.95, vs = 1.3e-3, delta = 1.4, sigma2 = 0.28 }
    free = ["friction.fc", "friction.fs", "friction.vs", "friction.delta", "friction.sigma2"]
"#;

fn stribeck(v: f64) -> f64 {
    let (fc, fs, vs, delta, s2) = (1.0, 1.5, 1e-3, 2.0, 0.4);
    v.signum() * (fc + (fs - fc) * (-(v.abs() / vs).powf(delta)).exp()) + s2 * v
}

#[test]
fn a_known_stribeck_curve_is_recovered_from_thirty_percent_off() {
    let v = velocities();
    let f: Vec<f64> = v.iter().map(|v| stribeck(*v)).collect();
    let r = fit_static("stribeck_exact", &v, &f, STRIBECK);
    let m = &r.models[0];
    for (p, want) in m.parameters.iter().zip([1.0, 1.5, 1e-3, 2.0, 0.4]) {
        assert!((p.value / want - 1.0).abs() < 1e-6, "{}: {} vs {want}", p.path, p.value);
    }
    assert!(m.fit.rms < 1e-9 && m.verdict.status == "identifiable", "{:?}", m.verdict);
}

#[test]
fn confidence_intervals_cover_the_truth_nineteen_times_in_twenty() {
    // 60 noisy replicas of the Stribeck case; each parameter's 95 % interval must hold the
    // true value in 90-99 % of them (54-59 of 60)
    let v = velocities();
    let truth = [1.0, 1.5, 1e-3, 2.0, 0.4];
    let mut covered = [0usize; 5];
    let mut g = Normal(2024);
    let n = 60;
    for k in 0..n {
        let f: Vec<f64> = v.iter().map(|v| stribeck(*v) + 0.01 * g.sample()).collect();
        let r = fit_static(&format!("cover{k}"), &v, &f, STRIBECK);
        for (i, p) in r.models[0].parameters.iter().enumerate() {
            covered[i] += (p.ci95[0] <= truth[i] && truth[i] <= p.ci95[1]) as usize;
        }
    }
    eprintln!("covered {covered:?} of {n}");
    for (i, c) in covered.iter().enumerate() {
        assert!((54..=59).contains(c), "parameter {i}: covered {c} of {n}");
    }
}

fn refused(csv: &str, columns: &str) -> String {
    let d = dir(&format!("bad{}", csv.len()));
    std::fs::write(d.join("bad.csv"), csv).unwrap();
    let src = format!(
        r#"
        [fit]
        name = "bad"
        mode = "static"
        [data]
        file = "bad.csv"
        columns = {columns}
        fit = [0.0, 100.0]
        [[model]]
        label = "cv"
        friction = {{ model = "coulomb_viscous" }}
        "#
    );
    Fit::from_toml(&src, &d).unwrap_err().to_string()
}

#[test]
fn malformed_data_is_refused_naming_row_and_column() {
    let good: String = (0..20).map(|k| format!("{k},{},1.0\n", 0.1 * k as f64)).collect();
    let cols = r#"{ t = "t", v = "v", f = "f" }"#;
    let e = refused(&format!("t,v\n{good}"), cols);
    assert!(e.contains("data.columns.f") && e.contains("no column `f`") && e.contains("`t`, `v`"), "{e}");
    let e = refused(&format!("t,v,f\n{good}20,abc,1\n"), cols);
    assert!(e.contains("line 22") && e.contains("`abc`") && e.contains("column `v`"), "{e}");
    let e = refused(&format!("t,v,f\n{good}20,NaN,1\n"), cols);
    assert!(e.contains("line 22") && e.contains("NaN") && e.contains("finite"), "{e}");
    let e = refused(&format!("t,v,f\n{good}5,0.1,1\n"), cols);
    assert!(e.contains("data.columns.t") && e.contains("line 22") && e.contains("does not increase"), "{e}");
    let e = refused("t,v,f\n0,1,1\n1,1,1\n", cols);
    assert!(e.contains("data.fit") && e.contains("2 samples") && e.contains("at least 10"), "{e}");
    let e = refused(&format!("t,v,f\n{good}"), r#"{ t = "t", v = "v", f = "f", w = "f" }"#);
    assert!(e.contains("data.columns.w") && e.contains("unknown signal"), "{e}");
}

#[test]
fn fc_and_fs_freed_together_from_fc_equal_fs_are_both_recovered() {
    // fs >= fc is the ratio fs/fc >= 1 to the optimiser: a start on fc = fs (the ratio on its
    // bound) moves off it; and a start with fs < fc starts on the boundary, with a note
    let v = velocities();
    let f: Vec<f64> = v.iter().map(|v| stribeck(*v)).collect();
    // (a [friction] table that breaks fs >= fc is bad input; a start value is repaired)
    for (tag, fs0) in [("equal", 1.2), ("below", 0.9)] {
        let model = format!(
            "[[model]]\nlabel = \"stribeck\"\nfriction = {{ model = \"stribeck\", fc = 1.2, fs = 1.2, vs = 1.3e-3, delta = 2.0, sigma2 = 0.3 }}\n\
             free = [\"friction.fc\", \"friction.fs\", \"friction.vs\", \"friction.sigma2\"]\n\
             start = {{ \"friction.fs\" = {fs0} }}\n"
        );
        let r = fit_static(&format!("fs-fc-{tag}"), &v, &f, &model);
        let m = &r.models[0];
        for (p, want) in m.parameters.iter().zip([1.0, 1.5, 1e-3, 0.4]) {
            assert!((p.value / want - 1.0).abs() < 1e-6, "{tag}: {}: {} vs {want}", p.path, p.value);
        }
        assert_eq!(m.notes.len(), usize::from(tag == "below"), "{tag}: {:?}", m.notes);
        assert_eq!(m.optimiser.failed_evaluations, 0, "{tag}: no trial point can break fs >= fc");
    }
}
