//! Simulation-mode identification end to end: the benchmark's force-driven LuGre mass over
//! its first slip (0-12 s at 100 Hz), the measurement simulated at rtol 1e-11 without noise,
//! three friction parameters freed by path from 5 % off. With frozen-grid differences the
//! fit returns to the truth; the cost it reports is the adaptive run's.

use crate::common;

use stiction::experiment::Experiment;
use stiction::identify::Fit;

const MODEL: &str = include_str!("../../../../bench/lugre_id/model.toml");

fn fit(jacobian: &str) -> stiction::identify::ModelFit {
    let model = MODEL.replace("t_end = 20.0", "t_end = 12.0").replace("interval = 0.001", "interval = 0.01");
    let truth = Experiment::from_toml(&model)
        .unwrap()
        .with("solver.rtol", 1e-11)
        .unwrap()
        .with("solver.atol", 1e-15)
        .unwrap()
        .run()
        .unwrap();
    let (t, x) = (truth.column("t").unwrap(), truth.column("x").unwrap());
    assert_eq!(t.len(), 1201);
    assert!(x.last().unwrap().abs() > 0.1, "the truth slides: x(12) = {}", x.last().unwrap());
    let d = common::csv_case(&format!("simulated-{jacobian}"), "m.csv", &["t", "x"], &[t, x]);
    std::fs::write(d.join("model.toml"), &model).unwrap();
    let src = format!(
        r#"
        [fit]
        name = "sim"
        mode = "simulation"
        experiment = "model.toml"
        jacobian = "{jacobian}"
        max_iter = 60
        [data]
        file = "m.csv"
        columns = {{ t = "t", x = "x" }}
        fit = [0.0, 12.0]
        [[model]]
        label = "lugre"
        free = ["friction.fc", "friction.fs", "friction.sigma2"]
        start = {{ "friction.fc" = 1.05, "friction.fs" = 1.46, "friction.sigma2" = 0.42 }}
        "#
    );
    Fit::from_toml(&src, &d).unwrap().run(&mut |_, _| {}).unwrap().models.remove(0)
}

#[test]
fn a_frozen_grid_fit_returns_to_the_truth_of_a_simulated_slip() {
    let m = fit("frozen");
    for (p, truth) in m.parameters.iter().zip([1.0, 1.5, 0.4]) {
        assert!((p.value / truth - 1.0).abs() < 1e-4, "{}: {} (truth {truth})", p.path, p.value);
    }
    // the data are a tighter-tolerance run of the same model: what is left is the fit's
    // integration error (rtol 1e-6 on x of 0.19 m), far below the 5 % start's misfit
    assert!(m.fit.rms < 1e-6, "RMS {:e}", m.fit.rms);
}
