//! The identification suite, reduced for CI: three cases of `bench/identification_suite`
//! made by its scipy script with `--small` (2 001 samples each; seed 20261225, truths, inputs,
//! noise and four starts drawn there, not here), fitted with every setting at its default, and
//! one lack-of-fit case (LuGre fitted to data of a Maxwell-slip law).
//!
//! What is held: a start that reaches the global optimum (residual RMS within 1.5 × the true
//! noise) is never called a lack of fit, a start that does not reach says so (lack of fit or
//! not converged), and the starts that reached when the suite was measured
//! (docs/identification.md) still reach.

use serde::Deserialize;
use std::path::PathBuf;
use stiction::identify::Fit;

#[derive(Deserialize)]
struct Truth {
    noise_sigma: f64,
    truth: Vec<f64>,
}

fn dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/id_suite").join(name)
}

/// Fit a shipped case; per start `(reached, status)`.
fn run(name: &str) -> Vec<(bool, &'static str, f64)> {
    let d = dir(name);
    let truth: Truth = serde_json::from_str(&std::fs::read_to_string(d.join("truth.json")).unwrap()).unwrap();
    let fit = Fit::from_file(d.join("fit.toml")).unwrap();
    let rep = fit.run(&mut |_, _| {}).unwrap();
    assert_eq!(rep.models.len(), 4, "{name}: four starts");
    rep.models
        .iter()
        .map(|m| {
            assert_eq!(m.parameters.len(), truth.truth.len());
            let ratio = m.fit.rms / truth.noise_sigma;
            (ratio <= 1.5, m.status, ratio)
        })
        .collect()
}

/// Every verdict honest; `reach` starts (by index) reach the optimum.
fn check(name: &str, reach: &[usize]) {
    let got = run(name);
    for (k, (reached, status, ratio)) in got.iter().enumerate() {
        if *reached {
            assert_ne!(
                *status, "lack_of_fit",
                "{name} start {k}: reached ({ratio:.3}) but called a lack of fit"
            );
        } else {
            assert!(
                matches!(*status, "lack_of_fit" | "not_converged"),
                "{name} start {k}: missed ({ratio:.3e} x the noise) but the verdict is {status}"
            );
        }
    }
    for &k in reach {
        assert!(got[k].0, "{name} start {k} no longer reaches the optimum: {:?}", got[k]);
    }
}

#[test]
fn dahl_on_a_spring_from_four_starts() {
    check("case01_dahl_spring", &[0, 1, 2, 3]);
}

#[test]
fn dahl_on_the_stick_slip_rig_from_four_starts() {
    check("case06_dahl_rig", &[0, 1, 2, 3]);
}

#[test]
fn maxwell_slip_on_the_rig_says_so_where_a_start_misses() {
    check("case18_maxwell_slip_rig", &[0, 1, 3]);
}

#[test]
fn lugre_fitted_to_maxwell_slip_data_is_a_lack_of_fit() {
    let fit = Fit::from_file(dir("lack_of_fit").join("fit.toml")).unwrap();
    let rep = fit.run(&mut |_, _| {}).unwrap();
    let m = &rep.models[0];
    assert_eq!((m.verdict.status, m.verdict.code), ("lack_of_fit", 2), "{:?}", m.verdict.words);
    assert!(m.verdict.words[0].starts_with("lack of fit: the model does not explain the data"));
    // the floor is the noise's, found without a model
    let truth: Truth = serde_json::from_str(
        &std::fs::read_to_string(dir("case18_maxwell_slip_rig").join("truth.json")).unwrap(),
    )
    .unwrap();
    let floor = m.verdict.diagnostics.noise_floor.unwrap().sigma;
    assert!(
        (floor / truth.noise_sigma - 1.0).abs() < 0.1,
        "noise floor {floor:e} vs {:e}",
        truth.noise_sigma
    );
}
