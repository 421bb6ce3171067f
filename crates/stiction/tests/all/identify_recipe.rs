//! The LuGre two-stage recipe on a prescribed motion with steady segments at six speeds in
//! both directions: the static curve from the segment means, σ0 and σ1 with that curve
//! held, then the joint refinement must land on the parameters that made the data.
//! (The data comes from this simulator — a consistency test of the recipe's stages, not of
//! the model; the closed-form checks of the modes are in identify_static/identify_prescribed.)

use crate::common;

use stiction::identify::Fit;
use stiction::Experiment;

#[test]
fn the_recipe_recovers_lugre_from_steady_segments_and_reversals() {
    // velocity: hold each speed 1.5 s, 0.1 s ramps between, both directions
    let speeds = [2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2];
    let mut pts = vec![(0.0, 0.0)];
    let mut t = 0.0;
    for s in speeds.iter().flat_map(|s| [*s, -*s]) {
        pts.push((t + 0.1, s));
        pts.push((t + 1.6, s));
        t += 1.6;
    }
    let points: Vec<String> = pts.iter().map(|(t, v)| format!("[{t}, {v}]")).collect();
    let exp = format!(
        r#"
        [experiment]
        name = "recipe_data"
        t_end = {t}
        [plant]
        type = "kinematic"
        [friction]
        model = "lugre"
        sigma0 = 1e5
        sigma1 = 300.0
        sigma2 = 0.4
        fc = 1.0
        fs = 1.5
        vs = 1e-3
        [input]
        type = "pwl"
        points = [{}]
        [solver]
        rtol = 1e-11
        atol = 1e-15
        [output]
        interval = 0.001
        "#,
        points.join(", ")
    );
    let r = Experiment::from_toml(&exp).unwrap().run().unwrap();
    assert!(r.status.is_success());
    let (tt, x, v, f) = (
        r.column("t").unwrap(),
        r.column("x").unwrap(),
        r.column("v").unwrap(),
        r.column("friction").unwrap(),
    );
    let d = common::csv_case("recipe", "lugre.csv", &["t", "x", "v", "f"], &[tt, x, v, f]);
    let src = format!(
        r#"
        [fit]
        name = "recipe"
        mode = "lugre_recipe"
        rtol = 1e-10
        segments = {{ min_duration = 0.5, tolerance = 0.01, min_speed = 1e-5 }}
        [data]
        file = "lugre.csv"
        columns = {{ t = "t", x = "x", v = "v", f = "f" }}
        fit = [0.0, {t}]
        [[model]]
        label = "lugre"
        friction = {{ model = "lugre", sigma0 = 7e4, sigma1 = 400.0, sigma2 = 0.3, fc = 1.3, fs = 1.2, vs = 1.5e-3 }}
        "#
    );
    let rep = Fit::from_toml(&src, &d).unwrap().run(&mut |_, _| {}).unwrap();
    let m = &rep.models[0];
    assert_eq!(m.stages.len(), 2, "static and presliding stages kept");
    let st: Vec<&str> = m.stages[0].parameters.iter().map(|p| p.path.as_str()).collect();
    assert_eq!(st, ["friction.fc", "friction.fs", "friction.vs", "friction.sigma2"]);
    // stage 1 alone is close: the means over each segment's second half (over whole
    // segments, which carry the bristle transient, fs came out 4 % and vs 10 % off)
    for (p, want) in m.stages[0].parameters.iter().zip([1.0, 1.5, 1e-3, 0.4]) {
        assert!((p.value / want - 1.0).abs() < 0.01, "stage 1 {}: {}", p.path, p.value);
    }
    let truth = [
        ("friction.sigma0", 1e5),
        ("friction.sigma1", 300.0),
        ("friction.sigma2", 0.4),
        ("friction.fc", 1.0),
        ("friction.fs", 1.5),
        ("friction.vs", 1e-3),
    ];
    for (path, want) in truth {
        let p = m.parameters.iter().find(|p| p.path == path).unwrap();
        assert!((p.value / want - 1.0).abs() < 1e-3, "{path}: {} vs {want}", p.value);
    }
}
