//! Helpers shared by the test files: a shipped experiment's path, a closed loop, a data file
//! for a fit.

pub mod modgraph;

use stiction::model::control::*;
use stiction::model::friction::FrictionModel;
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Solution};
use stiction::solve::Tolerance;

/// The path of the shipped experiment file `experiments/{name}.toml`.
#[allow(dead_code)]
pub fn shipped(name: &str) -> String {
    format!("{}/../../experiments/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A unit of feedback on a mass `m` (no spring) with friction `f`, exact stick, from rest at
/// `x0`, tolerances 1e-11/1e-13.
#[allow(clippy::too_many_arguments, dead_code)]
pub fn closed_loop(
    m: f64,
    f: Box<dyn FrictionModel>,
    law: Box<dyn Controller>,
    r: Reference,
    sampler: Option<Sampler>,
    x0: f64,
    t_end: f64,
    sampling: Sampling,
) -> (Solution, FrictionSystem) {
    let fb = Feedback::new(law, r, Actuator::default(), sampler);
    let mut sys = FrictionSystem::with_actuation(
        Box::new(Mass::new(m, 0.0).unwrap()),
        f,
        Treatment::Exact,
        Actuation::Feedback(fb),
    );
    let x = sys.initial_state(&[x0, 0.0]);
    let opts = Options { tol: Tolerance { rtol: 1e-11, atol: 1e-13 }, sampling, ..Options::default() };
    let sol = Simulator::new(opts).run(&mut sys, 0.0, &x, t_end);
    (sol, sys)
}

/// Write `columns` (named by `header`, one row per sample) as the CSV file `name` in a fresh
/// temporary folder for the test `tag`; returns the folder (fit files name the data relative
/// to it).
#[allow(dead_code)]
pub fn csv_case(tag: &str, name: &str, header: &[&str], columns: &[&[f64]]) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-{tag}-{}-{}", std::process::id(), unique()));
    std::fs::create_dir_all(&d).unwrap();
    let mut csv = header.join(",") + "\n";
    for k in 0..columns[0].len() {
        let row: Vec<String> = columns.iter().map(|c| format!("{:e}", c[k])).collect();
        csv += &(row.join(",") + "\n");
    }
    std::fs::write(d.join(name), csv).unwrap();
    d
}

/// A number no other call in this process gets: the tests of every file run in one process,
/// so a folder named by a test's tag and the process id alone could be another file's.
pub fn unique() -> usize {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}
