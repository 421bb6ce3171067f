//! Prescribed-motion identification against closed forms: a triangle motion drives the
//! contact, the force is computed without the simulator (the play operator of each
//! Maxwell-slip element; Dahl's exponential branches), and the fit must recover the
//! parameters from 30 % off. The residual error comes from the piecewise-linear velocity at
//! the reversals (a reversal between samples is cut short by `V dt / 2`).

use crate::common;

use stiction::identify::Fit;

const V: f64 = 1e-3; // stage speed [m/s]
const A: f64 = 1e-3; // stroke [m]
const DT: f64 = 1e-4; // sample interval [s]

/// Triangle motion 0 → A → 0 → A at speed V, sampled at DT: (t, x, v).
fn motion() -> Vec<(f64, f64, f64)> {
    let n = (3.0 * A / V / DT).round() as usize;
    (0..=n)
        .map(|k| {
            let t = k as f64 * DT;
            let phase = (t * V / A).rem_euclid(2.0);
            let (x, v) = if phase < 1.0 { (A * phase, V) } else { (A * (2.0 - phase), -V) };
            // the turning points sit on samples: the velocity there is zero
            let corner = (t * V / A - (t * V / A).round()).abs() < 1e-9 && k > 0 && k < n;
            (t, x, if corner { 0.0 } else { v })
        })
        .collect()
}

fn fit(name: &str, f: &[f64], model: &str) -> stiction::identify::ModelFit {
    let m = motion();
    let (t, x, v): (Vec<f64>, Vec<f64>, Vec<f64>) =
        (m.iter().map(|p| p.0).collect(), m.iter().map(|p| p.1).collect(), m.iter().map(|p| p.2).collect());
    let d = common::csv_case(&format!("prescribed-{name}"), "m.csv", &["t", "x", "v", "f"], &[&t, &x, &v, f]);
    let src = format!(
        r#"
        [fit]
        name = "{name}"
        mode = "prescribed"
        rtol = 1e-10
        [data]
        file = "m.csv"
        columns = {{ t = "t", x = "x", v = "v", f = "f" }}
        fit = [0.0, 3.0]
        {model}
        "#
    );
    Fit::from_toml(&src, &d).unwrap().run(&mut |_, _| {}).unwrap().models.remove(0)
}

#[test]
fn maxwell_slip_elements_are_recovered_from_the_play_operator() {
    let (k, w) = ([2e4, 5e3], [0.5, 1.0]);
    let mut z = [0.0f64; 2];
    let mut x_prev = 0.0;
    let f: Vec<f64> = motion()
        .iter()
        .map(|&(_, x, _)| {
            for i in 0..2 {
                let lim = w[i] / k[i];
                z[i] = (z[i] + x - x_prev).clamp(-lim, lim);
            }
            x_prev = x;
            k[0] * z[0] + k[1] * z[1]
        })
        .collect();
    let m = fit(
        "ms",
        &f,
        r#"[[model]]
        label = "ms"
        friction = { model = "maxwell_slip", k = [2.6e4, 3.5e3], w = [0.35, 1.3], sigma2 = 0.0 }
        free = ["friction.k1", "friction.k2", "friction.w1", "friction.w2"]"#,
    );
    for (p, want) in m.parameters.iter().zip([k[0], k[1], w[0], w[1]]) {
        assert!((p.value / want - 1.0).abs() < 2e-3, "{}: {} vs {want}", p.path, p.value);
    }
    assert!(m.fit.nrmse < 1e-3, "{:?}", m.fit);
}

#[test]
fn dahl_is_recovered_from_its_exponential_branches() {
    let (sigma, fc) = (1e4, 1.2);
    let mut fr = 0.0;
    let (mut xr, mut s) = (0.0, 1.0);
    let f: Vec<f64> = motion()
        .iter()
        .map(|&(t, x, _)| {
            // direction of the segment the sample ends: a reversal starts a new branch
            let dir =
                if (t * V / A).rem_euclid(2.0) < 1.0 - 1e-9 || t * V / A > 2.0 - 1e-9 { 1.0 } else { -1.0 };
            let dir = if (t * V / A - 1.0).abs() < 1e-9 { 1.0 } else { dir };
            if dir != s {
                fr = s * fc - (s * fc - fr) * (-sigma * (x - xr).abs() / fc).exp();
                xr = x;
                s = dir;
            }
            s * fc - (s * fc - fr) * (-sigma * (x - xr).abs() / fc).exp()
        })
        .collect();
    let m = fit(
        "dahl",
        &f,
        r#"[[model]]
        label = "dahl"
        friction = { model = "dahl", sigma = 1.3e4, fc = 0.84, i = 1.0 }
        free = ["friction.sigma", "friction.fc"]"#,
    );
    for (p, want) in m.parameters.iter().zip([sigma, fc]) {
        assert!((p.value / want - 1.0).abs() < 2e-3, "{}: {} vs {want}", p.path, p.value);
    }
}
