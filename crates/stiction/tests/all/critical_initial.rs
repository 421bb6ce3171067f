//! The dissertation's critical initial conditions with both `x0` and `v0` nonzero: the exact
//! map's classification from a moving start (the chart `charts/x0_v0_friction.toml`) against
//! the general simulator run from the same state (`experiments/sampled_p_coulomb.toml`, the
//! same drive): the same class at every point of a grid across the boundary, the same rest
//! position where it settles.

use stiction::analyses::SampledMapResult;
use stiction::analysis::sampled_friction::{classify, classify_from, Outcome};
use stiction::scenario::chart::Chart;
use stiction::Experiment;

fn chart() -> Chart {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../charts/x0_v0_friction.toml");
    Chart::parse(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_map_from_a_moving_start_agrees_with_the_simulator_across_the_basin_boundary() {
    let c = chart();
    let d = c.drive(0.1, 0.0);
    let base = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/sampled_p_coulomb.toml");
    let (mut settled, mut diverged) = (0, 0);
    for &x0 in &[0.02, 0.07, 0.12, 0.17] {
        for &v0 in &[-0.5, -0.25, 0.1, 0.3, 0.55] {
            let o = classify_from(&d, x0, v0, 4000, 100.0);
            let r = Experiment::from_file(base)
                .and_then(|e| e.with("output.plots", toml::Value::Array(vec![])))
                .and_then(|e| e.with("initial.x", x0))
                .and_then(|e| e.with("initial.v", v0))
                .unwrap()
                .run()
                .unwrap();
            let sm = r.analysis.get::<SampledMapResult>().unwrap();
            // the analysis runs the map from the run's own (x0, v0)
            assert_eq!(sm.class, o.name(), "({x0}, {v0})");
            let x = r.final_state[0];
            match o {
                Outcome::Settled { x: rest, .. } => {
                    settled += 1;
                    assert!(
                        (x - rest).abs() < 1e-8 && r.final_state[1] == 0.0,
                        "({x0}, {v0}): {x} vs {rest}"
                    );
                }
                Outcome::Diverged { .. } => {
                    diverged += 1;
                    let swing = (x0 * x0 + v0 * v0 / 10.0).sqrt();
                    assert!(!r.status.is_success() || x.abs() > 10.0 * swing, "({x0}, {v0}): x = {x}");
                }
                Outcome::Bounded { .. } => panic!("({x0}, {v0}) neither settles nor diverges"),
            }
        }
    }
    assert!(settled >= 4 && diverged >= 4, "the grid crosses the boundary: {settled} / {diverged}");
}

#[test]
fn at_rest_the_moving_start_is_the_classic_start_and_the_chart_row_is_its_classification() {
    let c = chart();
    let d = c.drive(0.1, 0.0);
    for x0 in [0.01, 0.1, 0.13, 0.15, 0.3] {
        assert_eq!(classify_from(&d, x0, 0.0, 4000, 100.0), classify(&d, x0, 4000, 100.0));
    }
    // the map is odd: (x0, v0) and (−x0, −v0) end mirrored
    let a = classify_from(&d, 0.05, 0.3, 4000, 100.0);
    let b = classify_from(&d, -0.05, -0.3, 4000, 100.0);
    match (a, b) {
        (Outcome::Settled { x: xa, .. }, Outcome::Settled { x: xb, .. }) => assert_eq!(xa, -xb),
        other => assert_eq!(other.0.name(), other.1.name()),
    }
    // a chart row: x0 and v0 from the axes, the class and rest position from the map
    let cols = c.columns();
    let at = |n: &str| cols.iter().position(|c| c == n).unwrap() - 1;
    let row = c.evaluate(0.07, 0.3);
    assert_eq!((row[at("x0")], row[at("v0")]), (0.07, 0.3));
    let o = classify_from(&d, 0.07, 0.3, 4000, 100.0);
    assert_eq!(row[at("class")], f64::from(o.code()));
    assert!(
        row[at("concave_envelope")].is_nan() && row[at("critical_amplitude")].is_nan(),
        "defined from rest"
    );
}
