//! The run API: experiments from files and code, parameters by path, typed results, and the
//! JSON summary as the serialisation of the result.

use stiction::analyses::{self, Analysis, BaseRun, BreakawayResult, PeriodResult, TurningPoint};
use stiction::analysis::crossings::Probe;
use stiction::scenario::Scenario;
use stiction::{Experiment, SpecError};

use crate::common;
use common::shipped;

#[test]
fn facade_runs_a_shipped_experiment_with_three_changes_and_its_json_is_the_result() {
    let mut runs = Experiment::from_file(shipped("lugre_stick_slip"))
        .unwrap()
        .with("plant.k", 2.5) // [N/m]
        .unwrap()
        .with("friction.fs", 1.4) // [N]
        .unwrap()
        .with("solver.rtol", 1e-9)
        .unwrap()
        .runs()
        .unwrap();
    let (out, opts) = quiet_options("api");
    let results = stiction::report::execute(&mut runs, &opts).unwrap();
    let r = &results[0];
    let p = r.analysis.get::<PeriodResult>().expect("a steady cycle");
    assert!(p.steady.converged && p.steady.period_s > 1.0, "{p:?}");
    assert_eq!(r.friction.parameters["fs"].value, 1.4);
    assert_eq!(r.spec.solver.rtol, 1e-9);
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("lugre_stick_slip.json")).unwrap()).unwrap();
    assert_eq!(written, serde_json::to_value(r).unwrap());
    assert_eq!(written["schema_version"], 2);
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn changed_parameters_change_the_result_exactly_as_a_changed_file_does() {
    let text = std::fs::read_to_string(shipped("coulomb_oscillator")).unwrap();
    let by_path = Experiment::from_toml(&text).unwrap().with("friction.fc", 0.5).unwrap().run().unwrap();
    let edited = text.replace("fc = 1.0    # [N]", "fc = 0.5");
    assert_ne!(edited, text);
    let by_file = Experiment::from_toml(&edited).unwrap().run().unwrap();
    assert_eq!(by_path.final_state, by_file.final_state);
    assert_eq!(by_path.column("x").unwrap(), by_file.column("x").unwrap());
    let base = Experiment::from_toml(&text).unwrap().run().unwrap();
    assert_ne!(base.final_state, by_path.final_state);
}

#[test]
fn paths_reach_variants_and_per_element_arrays_and_bad_paths_say_why() {
    let e = Experiment::from_file(shipped("lugre_breakaway")).unwrap();
    assert_eq!(e.variant_names(), ["rate2", "rate5", "rate10", "rate20", "rate30", "rate40", "rate50"]);
    let r = e
        .clone()
        .with("variant.rate5.input.rate", 6.0)
        .unwrap()
        .variant(Some("rate5"))
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(r.run, "lugre_breakaway-rate5");
    let b = r.analysis.get::<BreakawayResult>().unwrap();
    assert!((b.applied_force - 6.0 * b.t).abs() < 1e-9, "the ramp at 6 N/s: {b:?}");

    let err = |r: Result<Experiment, SpecError>| r.unwrap_err();
    let m = err(e.clone().with("plant.mass", 2.0));
    assert!(m.path == "plant.mass" && m.message.contains("unknown field"), "{m}");
    let m = err(e.clone().with("variant.fast.input.rate", 2.0));
    assert!(m.message.contains("no [[variant]] named `fast`") && m.message.contains("rate5"), "{m}");
    let m = err(e.clone().with("friction", 2.0));
    assert!(m.message.contains("section.key"), "{m}");
    assert!(e.clone().variant(Some("rate7")).unwrap_err().message.contains("did you mean"));
    // a value out of range is refused when the run is built, naming the field
    let m = e.clone().with("plant.m", -1.0).unwrap().run().unwrap_err();
    assert!(m.path == "plant.m" && m.message.contains("-1"), "{m}");

    let gms = r#"
        [experiment]
        name = "gms"
        t_end = 1.0
        [plant]
        type = "kinematic"
        [friction]
        model = "maxwell_slip"
        k = [1000.0, 2000.0]
        w = [0.1, 0.2]
        [input]
        type = "constant"
        value = 1e-3
    "#;
    let e = Experiment::from_toml(gms).unwrap();
    // regression: the scalar `sigma2` takes its default at any element count (it was
    // reported as a missing per-element array `sigma`), element arrays still must be given
    let m = Experiment::from_toml(&gms.replace("w = [0.1, 0.2]", "")).unwrap().run().unwrap_err();
    assert!(m.path == "friction.w" && m.message.contains("missing"), "{m}");
    let r = e.clone().with("friction.k[1]", 3000.0).unwrap().run().unwrap();
    assert_eq!(r.friction.parameters["k2"].value, 3000.0);
    let m = err(e.clone().with("friction.k[2]", 1.0));
    assert!(m.message.contains("index 2 is out of range") && m.message.contains("2 elements"), "{m}");
    let m = err(e.with("friction.fs[0]", 1.0));
    assert!(m.message.contains("not given as an array"), "{m}");
}

#[test]
fn hunting_period_is_the_steady_cycle_not_an_average_over_the_transient() {
    // Regression: over 150 s the mean of all intervals was 23.56 s (std 1.93); the limit
    // cycle's period is 24.437 s (LuGre paper Section IV-A, Kp 3, Ki 4, Kv 6, Table I).
    let r = Experiment::from_file(shipped("lugre_pid_hunting"))
        .unwrap()
        .with("experiment.t_end", 150.0)
        .unwrap()
        .with("output.interval", 1.0)
        .unwrap()
        .run()
        .unwrap();
    let p = r.analysis.get::<PeriodResult>().unwrap();
    assert!((p.steady.period_s - 24.437).abs() < 1e-3, "{p:?}");
    assert!(p.steady.converged && p.steady.discarded >= 2 && p.steady.std_s < 1e-5, "{p:?}");
    let naive: f64 = p.intervals.iter().sum::<f64>() / p.intervals.len() as f64;
    assert!((naive - 24.437).abs() > 0.5, "the plain mean is biased: {naive}");
    // the amplitude comes from the located turning points of the steady window
    assert!(p.x_min < 1.0 && p.x_max > 1.0 && (p.amplitude - 0.5 * (p.x_max - p.x_min)).abs() < 1e-15);
}

#[test]
fn turning_points_of_the_coulomb_oscillator_are_located_events_at_the_closed_form() {
    // m 2, k 8, Fc 1, x0 10.5 Fc/k: extremes every pi sqrt(m/k) = pi/2, each 2 Fc/k = 0.25
    // closer to zero; it sticks for good at -0.0625 (no reversal there).
    let r = Experiment::from_file(shipped("coulomb_oscillator"))
        .unwrap()
        .with("analysis.extrema", stiction::Value::Table(Default::default()))
        .unwrap()
        .run()
        .unwrap();
    let tp = r.analysis.get::<Vec<TurningPoint>>().unwrap();
    assert_eq!(tp.len(), 4, "{tp:?}");
    for (k, p) in tp.iter().enumerate() {
        let n = (k + 1) as f64;
        let x = (1.3125 - 0.25 * n) * if k % 2 == 0 { -1.0 } else { 1.0 };
        assert!((p.t - n * std::f64::consts::FRAC_PI_2).abs() < 1e-8, "{p:?}");
        assert!((p.x - x).abs() < 1e-9 && p.maximum == (k % 2 == 1), "{p:?} vs {x}");
    }
    assert_eq!(r.events.by_kind["minimum"], 2);
    assert_eq!(r.events.by_kind["maximum"], 2);
}

/// A toy analysis, defined and registered here: the largest contact speed seen at its
/// turning points' midpoints does not matter — it counts upward crossings of a level.
struct UpCrossings;

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct UpConfig {
    level: f64,
}

impl Analysis for UpCrossings {
    const NAME: &'static str = "up_crossings";
    const DOC: &'static str = "number of upward crossings of a velocity level";
    type Config = UpConfig;
    type Output = usize;
    fn prepare(cfg: &UpConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        if !cfg.level.is_finite() {
            return Err(SpecError::at("level", "must be finite"));
        }
        Ok(vec![Probe::level(sc.velocity_index.unwrap(), cfg.level)])
    }
    fn evaluate(_: &UpConfig, run: &BaseRun<'_>) -> Result<usize, String> {
        Ok(run.crossings[0].iter().filter(|c| c.up).count())
    }
}

#[test]
fn an_analysis_of_ones_own_is_one_impl_and_one_registration() {
    let e = Experiment::from_file(shipped("coulomb_oscillator"))
        .unwrap()
        .register(analyses::entry::<UpCrossings>())
        .with("analysis.up_crossings.level", 0.5)
        .unwrap();
    let r = e.run().unwrap();
    // v(t) of the half cycles with positive velocity: peak (x_k - Fc/k) sqrt(k/m) > 0.5 twice
    assert_eq!(r.analysis.get::<usize>(), Some(&2));
    assert!(r.to_json().contains("\"up_crossings\": 2"));
    let bad = e.with("analysis.up_crossings.level", f64::NAN).unwrap().run().unwrap_err();
    assert_eq!(bad.path, "analysis.up_crossings.level");
    // without registration the name is refused, with the known names
    let m = Experiment::from_file(shipped("coulomb_oscillator"))
        .unwrap()
        .with("analysis.up_crossings.level", 0.5)
        .unwrap()
        .run()
        .unwrap_err();
    assert!(m.message.contains("unknown analysis `up_crossings`") && m.message.contains("period"), "{m}");
}

#[test]
fn output_times_and_window_give_exactly_the_asked_rows() {
    // undamped oscillator without friction: x = cos(2 t)
    let src = r#"
        [experiment]
        name = "osc"
        t_end = 10.0
        [plant]
        type = "mass"
        m = 1.0
        k = 4.0
        [friction]
        model = "viscous"
        sigma2 = 0.0
        [initial]
        x = 1.0
        [solver]
        rtol = 1e-11
        atol = 1e-13
    "#;
    let times = [0.5, 1.0, 2.5, 3.1, 9.75];
    let e = Experiment::from_toml(src).unwrap();
    let r = e.clone().with("output.times", times.to_vec()).unwrap().run().unwrap();
    assert_eq!(r.t(), times);
    for (t, x) in r.t().iter().zip(r.column("x").unwrap()) {
        assert!((x - (2.0 * t).cos()).abs() < 1e-8, "x({t}) = {x}");
    }
    let w =
        e.clone().with("output.interval", 0.5).unwrap().with("output.t_start", 7.0).unwrap().run().unwrap();
    assert_eq!(w.t().first(), Some(&7.0));
    assert_eq!(w.t().len(), 7); // 7.0, 7.5, ..., 10.0
    let m = e.clone().with("output.times", vec![1.0, 0.5]).unwrap().run().unwrap_err();
    assert!(m.path == "output.times" && m.message.contains("ascend"), "{m}");
    let m = e.with("output.times", vec![11.0]).unwrap().run().unwrap_err();
    assert!(m.message.contains("out of range"), "{m}");
}

#[test]
fn initial_takes_controller_states_by_name() {
    // PI on a frictionless unit mass, e = r - x = 0 at the start: u(0) = Ki * integral_e(0)
    let src = r#"
        [experiment]
        name = "pi"
        t_end = 1.0
        [plant]
        type = "mass"
        [friction]
        model = "viscous"
        sigma2 = 0.0
        [controller]
        type = "pid"
        kp = 2.0
        ki = 3.0
        [initial]
        integral_e = 0.2
    "#;
    let r = Experiment::from_toml(src).unwrap().run().unwrap();
    assert_eq!(r.column("integral_e").unwrap()[0], 0.2);
    assert!((r.column("u").unwrap()[0] - 0.6).abs() < 1e-15);
    let m = Experiment::from_toml(src).unwrap().with("initial.integral", 0.2).unwrap().run().unwrap_err();
    assert!(m.path == "initial.integral" && m.message.contains("integral_e"), "{m}");
}

#[test]
fn every_listed_parameter_of_every_shipped_experiment_is_addressable_and_checked() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let e = Experiment::from_file(&path).unwrap();
        let params = e.parameters().unwrap();
        assert!(params.iter().any(|p| p.path.starts_with("friction.")), "{}", path.display());
        for p in params {
            // the value as listed round-trips through its path
            let same = e.clone().with(&p.path, p.value).unwrap().parameters().unwrap();
            assert!(same.iter().any(|q| q.path == p.path && q.value == p.value), "{}", p.path);
            // a value outside the bounds (or NaN where any finite number is allowed) is refused
            // naming the path
            let s = &p.spec;
            let bad = if s.min.is_finite() { s.min - 1.0 } else { f64::NAN };
            let refused = match e.clone().with(&p.path, bad) {
                Err(err) => err,
                Ok(bent) => bent
                    .runs()
                    .err()
                    .unwrap_or_else(|| panic!("{}: {} = {bad} accepted", path.display(), p.path)),
            };
            assert!(refused.path.ends_with(&p.path), "{}: {} -> {refused}", path.display(), p.path);
            checked += 1;
        }
    }
    assert!(checked > 150, "{checked} parameters checked");
}

#[test]
fn sampled_map_analysis_agrees_with_the_simulator_and_refuses_other_drives() {
    // P control at ts = 0.05 s on a unit mass with Fc = Fs = 0.1 N and c = 0.2 N s/m: the exact
    // map and the general simulator are independent; both must rest at the same position
    let src = r#"
        [experiment]
        name = "zoh"
        t_end = 40.0
        [plant]
        type = "mass"
        [friction]
        model = "coulomb_viscous"
        fc = 0.1
        fs = 0.1
        sigma2 = 0.2
        [controller]
        type = "pid"
        kp = 10.0
        kd = 0.5
        [reference]
        type = "constant"
        value = 0.25
        [sampling]
        ts = 0.05
        [initial]
        x = 1.0
        [solver]
        rtol = 1e-11
        atol = 1e-13
        [output]
        interval = 1.0
        [analysis.sampled_map]
    "#;
    let r = Experiment::from_toml(src).unwrap().run().unwrap();
    let m = r.analysis.get::<stiction::analyses::SampledMapResult>().unwrap();
    assert_eq!(m.class, "settled", "{m:?}");
    assert!(m.settles_within_run && m.spectral_radius < 1.0, "{m:?}");
    let rest = m.rest_x.unwrap();
    assert!((rest - 0.25).abs() <= 0.1 / 10.0 + 1e-12, "inside the dead zone |e| <= F/kp: {rest}");
    assert!((m.simulated_x - rest).abs() < 1e-9, "simulator {} vs map {rest}", m.simulated_x);
    // a drive the map does not describe is refused when the analysis is prepared
    let e = Experiment::from_toml(src).unwrap().with("controller.ki", 1.0).unwrap().run().unwrap_err();
    assert!(e.path == "analysis.sampled_map" && e.message.contains("ki = 0"), "{e}");
}

#[test]
fn a_variant_is_merged_into_the_base_without_the_other_variants() {
    // merging each variant into a base that still held every variant made validation
    // quadratic (4000 variants: 24 s; now 0.18 s, measured with `stiction validate`)
    let mut src = String::from("[experiment]\nname = \"p\"\nt_end = 1.0\n[plant]\ntype = \"mass\"\nm = 1.0\n[friction]\nmodel = \"coulomb\"\n");
    for k in 0..50 {
        src += &format!("[[variant]]\nname = \"v{k}\"\n[variant.plant]\nm = {}\n", 1.0 + k as f64);
    }
    let specs = stiction::scenario::run_specs(&src).unwrap();
    assert_eq!(specs.len(), 51);
    assert_eq!(specs[0].spec.variant.len(), 50);
    for (k, s) in specs[1..].iter().enumerate() {
        assert!(s.spec.variant.is_empty(), "variant {k} carries {} variants", s.spec.variant.len());
        assert!(
            matches!(&s.spec.plant, stiction::scenario::spec::PlantSpec::Mass(p) if p.m == 1.0 + k as f64)
        );
    }
}

#[test]
fn a_study_point_with_a_bad_value_is_a_row_naming_the_field_and_unchecked_set_equals_set() {
    use stiction::experiment::study::Study;
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments"));
    let text = "[study]\nname = \"m\"\nbase = \"coulomb_oscillator.toml\"\nmetrics = [\"final.x\"]\n\
                [[axis]]\npath = \"plant.m\"\nvalues = [2.0, -1.0]\n";
    let s = Study::parse(text, dir).unwrap();
    let (ok, bad) = (s.evaluate(0), s.evaluate(1));
    assert_eq!(ok.status, "success");
    assert_eq!(bad.status, "spec_error");
    assert!(bad.message.contains("plant.m") && bad.message.contains("out of range"), "{}", bad.message);
    // the study's unchecked change is the checked one's document
    let base = Experiment::from_file(dir.join("coulomb_oscillator.toml")).unwrap();
    let (mut a, mut b) = (base.clone(), base);
    a.set("plant.m", 3.0).unwrap();
    b.set_unchecked("plant.m", 3.0).unwrap();
    assert_eq!(a.document(), b.document());
    let (mut a2, mut b2) = (a.clone(), b.clone());
    a2.set("input.value", 0.5).unwrap(); // a section the file leaves out is written resolved
    b2.set_unchecked("input.value", 0.5).unwrap();
    assert_eq!(a2.document(), b2.document());
}

#[test]
fn solver_step_control_is_read_from_the_file_and_an_unknown_one_is_refused() {
    let text = std::fs::read_to_string(shipped("lugre_stick_slip")).unwrap();
    assert!(text.contains("[solver]"));
    let pi = text.replace("[solver]", "[solver]\nstep_control = \"pi\"");
    let a = Experiment::from_toml(&text).unwrap().run().unwrap();
    let b = Experiment::from_toml(&pi).unwrap().run().unwrap();
    assert_eq!(b.spec.solver.step_control, stiction::scenario::spec::StepControlSpec::Pi);
    // the same trajectory to the run's tolerance, but another step sequence
    let (xa, xb) = (a.final_state[0], b.final_state[0]);
    assert!((xa - xb).abs() < 1e-6 * xa.abs().max(1e-3), "{xa} vs {xb}");
    assert_ne!(a.column("t").unwrap().len(), 0);
    let predictive = text.replace("[solver]", "[solver]\nstep_control = \"predictive\"");
    let c = Experiment::from_toml(&predictive).unwrap().run().unwrap();
    assert_eq!(c.spec.solver.step_control, stiction::scenario::spec::StepControlSpec::Predictive);
    let xc = c.final_state[0];
    assert!((xa - xc).abs() < 1e-6 * xa.abs().max(1e-3), "{xa} vs {xc}");
    let bad = text.replace("[solver]", "[solver]\nstep_control = \"pid\"");
    let e = Experiment::from_toml(&bad).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("step_control") && e.contains("integral") && e.contains("predictive"), "{e}");
}

#[test]
fn a_file_whose_runs_execute_in_parallel_returns_them_in_order_each_as_run_alone() {
    // three runs (base, plain_pid, clegg) with events and resets: executed together (in
    // parallel, writing files) each is the run executed alone in memory
    let e = Experiment::from_file(shipped("reset_integral_coulomb")).unwrap();
    let alone = e.run_all().unwrap();
    let (out, opts) = quiet_options("par");
    let together = stiction::report::execute(&mut e.runs().unwrap(), &opts).unwrap();
    let names: Vec<&str> = together.iter().map(|r| r.run.as_str()).collect();
    assert_eq!(
        names,
        ["reset_integral_coulomb", "reset_integral_coulomb-plain_pid", "reset_integral_coulomb-clegg"]
    );
    for (a, b) in alone.iter().zip(&together) {
        assert_eq!(a.run, b.run);
        assert_eq!(a.final_state, b.final_state, "{}", a.run);
        assert_eq!(a.events, b.events, "{}", a.run);
        assert_eq!(a.stats.accepted_steps, b.stats.accepted_steps, "{}", a.run);
        // its CSV holds its own trajectory: the last row is the final state
        let csv = std::fs::read_to_string(out.join(format!("{}.csv", b.run))).unwrap();
        let last: Vec<f64> = csv.lines().last().unwrap().split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(last[1..1 + b.final_state.len()], b.final_state[..], "{}", b.run);
    }
    let _ = std::fs::remove_dir_all(out);
}

/// A temporary output folder named by `tag` and options writing the file's data there
/// without figures or progress bars.
fn quiet_options(tag: &str) -> (std::path::PathBuf, stiction::report::RunOptions) {
    let out = std::env::temp_dir().join(format!("stiction-{tag}-{}", std::process::id()));
    let opts = stiction::report::RunOptions {
        out_dir: out.clone(),
        formats: None,
        plots: Some(vec![]),
        progress: stiction::report::recorders::ProgressMode::Off,
    };
    (out, opts)
}

#[test]
fn figures_drawn_beside_the_analyses_finish_and_leave_the_results_as_without_them() {
    // lugre_pid_hunting: base and variant in parallel, the base's limit cycle shot with
    // parallel difference runs while its figure is drawn as a pool task beside it;
    // solver_dependence: more runs than pool threads, each drawing its figures. Drawn on a
    // thread of their own joined by a rayon worker, the figures of the second deadlocked the
    // pool: both are watched by a deadline
    for name in ["lugre_pid_hunting", "solver_dependence"] {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let e = Experiment::from_file(shipped(name)).unwrap();
            let (out, mut with_figures) = quiet_options(&format!("figures-{name}"));
            with_figures.plots = None; // the file's own: PNG
            let (bare_out, bare) = quiet_options(&format!("no-figures-{name}"));
            let drawn =
                stiction::report::execute(&mut e.runs().unwrap(), &with_figures).map_err(|e| e.to_string());
            let plain = stiction::report::execute(&mut e.runs().unwrap(), &bare).map_err(|e| e.to_string());
            let _ = std::fs::remove_dir_all(bare_out);
            tx.send((out, drawn, plain)).unwrap();
        });
        let (out, drawn, plain) =
            rx.recv_timeout(std::time::Duration::from_secs(300)).expect("not done in 300 s (a deadlock?)");
        let (drawn, plain) = (drawn.unwrap(), plain.unwrap());
        assert!(drawn.len() >= 2 && drawn.len() == plain.len(), "{name}");
        let comparable = |r: &stiction::RunResult| {
            let mut j: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
            j["stats"]["wall_s"] = serde_json::Value::Null;
            j["files"] = serde_json::Value::Null;
            j
        };
        for (a, b) in drawn.iter().zip(&plain) {
            assert_eq!(comparable(a), comparable(b), "{}", a.run);
        }
        // the files in order: data, the run's figures, the JSON (then the set's overlays)
        let names: Vec<&str> = drawn[0].files.iter().map(|f| f.rsplit('/').next().unwrap()).collect();
        assert_eq!(names.first(), Some(&format!("{name}.csv").as_str()), "{names:?}");
        assert!(names[1].starts_with(name) && names[1].ends_with(".png"), "{names:?}");
        for f in &drawn[0].files {
            let bytes = std::fs::read(f).unwrap_or_else(|e| panic!("{f}: {e}"));
            if f.ends_with(".png") {
                assert_eq!(bytes[..8], *b"\x89PNG\r\n\x1a\n", "{f}");
            }
        }
        if name == "lugre_pid_hunting" {
            assert!(drawn[0].analysis.get::<analyses::LimitCycleResult>().is_some_and(|c| c.converged));
            assert_eq!(
                names[..3],
                ["lugre_pid_hunting.csv", "lugre_pid_hunting-timeseries.png", "lugre_pid_hunting.json"]
            );
        }
        let _ = std::fs::remove_dir_all(out);
    }
}
