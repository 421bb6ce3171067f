//! Monte-Carlo coverage of the Newey–West 95 % intervals under coloured noise.
//!
//! Three of the suite's cases (`tests/data/id_suite`, truths drawn by its scipy script): the
//! clean signal is each case's experiment at its truth (rtol 1e-10), and each of 50 replicas
//! adds first-order filtered noise (`e_i = 0.9 e_{i−1} + √(1 − 0.81) w_i`, correlated over ~10
//! samples, at the case's noise level). Each replica is fitted from the truth (one horizon, no
//! exploration: the question is the intervals, not the search). Held: the Newey–West
//! intervals cover the truth in at least 90 % of the replicas, pooled over each case's
//! parameters, and more often than the classical ones (which assume white residuals).
//!
//! Measured (2026-12-25, prewhitened Newey–West; per parameter, of 50): Dahl rig 46, 46, 45;
//! Dahl spring 49, 43, 50; Maxwell-slip rig 50, 50, 50, 50, 50, 50, 49 — classical 49/150,
//! 65/150, 273/350. The band of 90–98 % per parameter holds for 5 of these 13: the
//! intervals are conservative where the data hardly determine a parameter (the Maxwell-slip
//! elements) and one Dahl parameter is covered 86 % of the time. Not prewhitened, the same
//! estimator covered 88.7 % pooled on the Dahl rig (the Bartlett sum's bias).

use serde::Deserialize;
use std::path::PathBuf;
use stiction::experiment::Experiment;
use stiction::identify::Fit;

#[derive(Deserialize)]
struct Truth {
    noise_sigma: f64,
    truth: Vec<f64>,
    free: Vec<String>,
}

const REPLICAS: usize = 50;

fn normals(n: usize, seed: u64) -> Vec<f64> {
    stiction::core::seeded::normals(n, seed)
}

/// `(covered by Newey–West, covered by the classical interval, total)` over replicas and
/// parameters of one case.
fn coverage(name: &str) -> (usize, usize, usize) {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/id_suite").join(name);
    let truth: Truth = serde_json::from_str(&std::fs::read_to_string(d.join("truth.json")).unwrap()).unwrap();
    let model = std::fs::read_to_string(d.join("model.toml")).unwrap();
    let clean = Experiment::from_toml(&model.replace("model.toml", ""))
        .unwrap()
        .with("solver.rtol", 1e-10)
        .unwrap()
        .with("solver.atol", 1e-14)
        .unwrap()
        .run()
        .unwrap();
    let (t, x) = (clean.column("t").unwrap().to_vec(), clean.column("x").unwrap().to_vec());
    let work = std::env::temp_dir().join(format!("stiction-coverage-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    std::fs::write(work.join("model.toml"), &model).unwrap();
    if d.join("input.csv").exists() {
        std::fs::copy(d.join("input.csv"), work.join("input.csv")).unwrap();
    }
    let starts: Vec<String> =
        truth.free.iter().zip(&truth.truth).map(|(p, v)| format!("\"{p}\" = {v:e}")).collect();
    let free: Vec<String> = truth.free.iter().map(|p| format!("\"{p}\"")).collect();
    let fit_src = format!(
        "[fit]\nname = \"mc\"\nmode = \"simulation\"\nexperiment = \"model.toml\"\nhorizons = 0\nexplore = 0\n\
         max_iter = 30\n[data]\nfile = \"data.csv\"\ncolumns = {{ t = \"t\", x = \"x\" }}\nfit = [0.0, {}]\n\
         [[model]]\nlabel = \"mc\"\nfree = [{}]\nstart = {{ {} }}\n",
        t[t.len() - 1],
        free.join(", "),
        starts.join(", ")
    );
    let (mut nw, mut classical, mut total) = (0, 0, 0);
    let mut per = vec![0usize; truth.truth.len()];
    for rep in 0..REPLICAS {
        let w = normals(t.len(), 1000 + rep as u64);
        let mut e = 0.0;
        let mut csv = String::from("t,x\n");
        for (i, (ti, xi)) in t.iter().zip(&x).enumerate() {
            e = if i == 0 { w[0] } else { 0.9 * e + (1.0f64 - 0.81).sqrt() * w[i] };
            csv += &format!("{ti:e},{:e}\n", xi + truth.noise_sigma * e);
        }
        std::fs::write(work.join("data.csv"), csv).unwrap();
        let m = Fit::from_toml(&fit_src, &work).unwrap().run(&mut |_, _| {}).unwrap().models.remove(0);
        for (i, (p, v)) in m.parameters.iter().zip(&truth.truth).enumerate() {
            per[i] += usize::from(p.ci95_hac[0] <= *v && *v <= p.ci95_hac[1]);
            nw += usize::from(p.ci95_hac[0] <= *v && *v <= p.ci95_hac[1]);
            classical += usize::from(p.ci95[0] <= *v && *v <= p.ci95[1]);
            total += 1;
        }
    }
    eprintln!("{name}: Newey-West {nw} of {total} (per parameter {per:?} of {REPLICAS}), classical {classical} of {total}");
    (nw, classical, total)
}

fn check(name: &str) {
    let (nw, classical, total) = coverage(name);
    let share = nw as f64 / total as f64;
    assert!(share >= 0.90, "{name}: Newey-West covers {nw} of {total} (classical {classical})");
    assert!(classical < nw, "{name}: the classical intervals should cover less under coloured noise");
}

#[test]
fn newey_west_intervals_cover_dahl_on_a_spring() {
    check("case01_dahl_spring");
}

#[test]
fn newey_west_intervals_cover_dahl_on_the_rig() {
    check("case06_dahl_rig");
}

#[test]
fn newey_west_intervals_cover_maxwell_slip_on_the_rig() {
    check("case18_maxwell_slip_rig");
}
