//! `stiction fit` end to end: a static fit from a CSV file writes its report, series, fitted
//! section and table; bad fit files and data exit 2 naming the field.

use std::process::Command;

fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_stiction"))
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-fit-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const FIT: &str = r#"
[fit]
name = "cv"
mode = "static"
[data]
file = "pairs.csv"
columns = { t = "t", v = "v", f = "F" }
scale = { f = 1e-3 }             # the file has mN
fit = [0.0, 19.0]
validate = [20.0, 39.0]
[[model]]
label = "coulomb_viscous"
friction = { model = "coulomb_viscous", fc = 0.5, fs = 2.0, sigma2 = 1.0 }
"#;

fn write_case(tag: &str, fit: &str) -> std::path::PathBuf {
    let d = temp_dir(tag);
    let mut csv = String::from("t,v,F\n");
    for k in 0..40 {
        let v = (if k % 2 == 0 { 1.0 } else { -1.0 }) * 0.01 * (1.0 + k as f64);
        let f = 1e3 * (0.8 * f64::signum(v) + 3.0 * v);
        csv += &format!("{k},{v},{f}\n");
    }
    std::fs::write(d.join("pairs.csv"), csv).unwrap();
    std::fs::write(d.join("fit.toml"), fit).unwrap();
    d
}

#[test]
fn a_static_fit_writes_report_series_fitted_section_and_plots() {
    let d = write_case("ok", FIT);
    let out = d.join("out");
    let o = exe()
        .args(["fit", d.join("fit.toml").to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("95 % CI") && stdout.contains("friction.fc") && stdout.contains("validation"),
        "{stdout}"
    );
    let rep: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("cv.fit.json")).unwrap()).unwrap();
    let m = &rep["models"][0];
    assert_eq!(m["parameters"][0]["path"], "friction.fc");
    assert!((m["parameters"][0]["value"].as_f64().unwrap() - 0.8).abs() < 1e-9, "{m}");
    assert!((m["parameters"][1]["value"].as_f64().unwrap() - 3.0).abs() < 1e-8, "{m}");
    assert_eq!(m["verdict"]["code"], 0);
    assert!(m["validation"]["rms"].as_f64().unwrap() < 1e-9);
    let fitted = std::fs::read_to_string(out.join("cv_coulomb_viscous.fitted.toml")).unwrap();
    let t: toml::Table = toml::from_str(&fitted).unwrap();
    assert_eq!(t["friction"]["model"].as_str(), Some("coulomb_viscous"));
    let series = std::fs::read_to_string(out.join("cv_coulomb_viscous.csv")).unwrap();
    assert_eq!(series.lines().count(), 41, "header and 40 pairs");
    // the columns carry their units (a static fit of the friction force)
    assert_eq!(
        series.lines().next().unwrap(),
        "t [s],x [m],v [m/s],measured [N],model [N],residual [N],window"
    );
    assert!(
        series.lines().nth(1).unwrap().ends_with(",fit")
            && series.lines().last().unwrap().ends_with(",validation")
    );
    assert!(out.join("cv_coulomb_viscous.png").exists() && out.join("cv_force_velocity.png").exists());
}

#[test]
fn bad_fit_files_exit_two_naming_the_field() {
    for (tag, change, needles) in [
        ("col", ("v = \"v\"", "v = \"vel\""), vec!["data.columns.v", "no column `vel`"]),
        ("mode", ("mode = \"static\"", "mode = \"statik\""), vec!["unknown variant `statik`"]),
        (
            "free",
            ("label = \"coulomb_viscous\"", "label = \"cv\"\nfree = [\"friction.mu\"]"),
            vec!["model[0].free", "friction.mu"],
        ),
        (
            "bound",
            (
                "label = \"coulomb_viscous\"",
                "label = \"cv\"\nfree = [\"friction.fc\"]\nbounds = { \"friction.fc\" = [2.0, 1.0] }",
            ),
            vec!["model[0].bounds", "lo < hi"],
        ),
        ("window", ("fit = [0.0, 19.0]", "fit = [100.0, 200.0]"), vec!["data.fit", "0 samples"]),
        ("name", ("name = \"cv\"", "name = \"../cv\""), vec!["fit.name"]),
    ] {
        let d = write_case(tag, &FIT.replace(change.0, change.1));
        let o = exe()
            .args(["fit", d.join("fit.toml").to_str().unwrap(), "--out", d.join("out").to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{tag}: {err}");
        for n in needles {
            assert!(err.contains(n), "{tag}: `{n}` not in {err}");
        }
    }
}

#[test]
fn a_prescribed_fit_writes_an_experiment_that_reruns_the_fitted_model() {
    let d = temp_dir("rerun");
    // triangle motion 0 -> 1 mm -> 0 -> 1 mm at 1 mm/s; two elasto-slide elements (play operator)
    let (k, w) = ([2e4, 5e3], [0.5, 1.0]);
    let mut z = [0.0f64; 2];
    let mut csv = String::from("t,x_mm,F\n");
    let mut x_prev = 0.0;
    for i in 0..=3000 {
        let t = i as f64 * 1e-3;
        let ph = t.rem_euclid(2.0);
        let x = 1e-3 * if ph < 1.0 { ph } else { 2.0 - ph };
        for e in 0..2 {
            z[e] = (z[e] + x - x_prev).clamp(-w[e] / k[e], w[e] / k[e]);
        }
        x_prev = x;
        csv += &format!("{t},{},{}\n", x * 1e3, k[0] * z[0] + k[1] * z[1]);
    }
    std::fs::write(d.join("tri.csv"), csv).unwrap();
    let fit = r#"
[fit]
name = "ms"
mode = "prescribed"
[data]
file = "tri.csv"
columns = { t = "t", x = "x_mm", f = "F" }
scale = { x = 1e-3 }
fit = [0.0, 3.0]
[[model]]
label = "two"
friction = { model = "maxwell_slip", k = [2.5e4, 4e3], w = [0.4, 1.2], sigma2 = 0.0 }
free = ["friction.k1", "friction.k2", "friction.w1", "friction.w2"]
"#;
    std::fs::write(d.join("fit.toml"), fit).unwrap();
    let out = d.join("out");
    let o = exe()
        .args(["fit", d.join("fit.toml").to_str().unwrap(), "--out", out.to_str().unwrap(), "--no-plots"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rerun = d.join("rerun");
    let fitted = out.join("ms_two.fitted.toml");
    let o = exe()
        .args(["run", fitted.to_str().unwrap(), "--out", rerun.to_str().unwrap(), "--format", "csv"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the re-run's friction at the sample times is the fit's model column
    let read = |p: &std::path::Path| -> Vec<Vec<String>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .map(|l| l.split(',').map(String::from).collect())
            .collect()
    };
    let series = read(&out.join("ms_two.csv"));
    let run = read(&rerun.join("ms_two_fitted.csv"));
    // a run's CSV header carries units (`friction [N]`)
    let col = |rows: &[Vec<String>], name: &str| {
        rows[0].iter().position(|c| stiction::scenario::data_file::header_is(c, name)).unwrap()
    };
    let (rt, rf) = (col(&run, "t"), col(&run, "friction"));
    let (st, sm) = (col(&series, "t"), col(&series, "model"));
    let mut compared = 0;
    for row in &series[1..] {
        let t: f64 = row[st].parse().unwrap();
        if let Some(r) = run[1..].iter().find(|r| (r[rt].parse::<f64>().unwrap() - t).abs() < 1e-9) {
            let (a, b): (f64, f64) = (r[rf].parse().unwrap(), row[sm].parse().unwrap());
            assert!((a - b).abs() < 1e-6, "t = {t}: re-run {a} vs fit {b}");
            compared += 1;
        }
    }
    assert!(compared > 2900, "compared {compared} samples");
}

#[test]
fn a_model_whose_start_cannot_be_run_is_failed_and_the_others_are_still_fitted() {
    // the suite's small Dahl case: start 0 has the exponent i = 0.60 < 1 (a non-Lipschitz
    // rate) where the run exhausts its step budget; one horizon and no exploration keep it there
    let case = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../stiction/tests/data/id_suite/case01_dahl_spring");
    let d = temp_dir("failed-start");
    let src = std::fs::read_to_string(case.join("fit.toml"))
        .unwrap()
        .replace(
            "experiment = \"model.toml\"",
            &format!("experiment = {:?}\nhorizons = 0\nexplore = 0\nmax_iter = 2", case.join("model.toml")),
        )
        .replace("file = \"data.csv\"", &format!("file = {:?}", case.join("data.csv")));
    std::fs::write(d.join("fit.toml"), src).unwrap();
    let out = d.join("out");
    let o = exe()
        .args(["fit", d.join("fit.toml").to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let rep: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("case01_dahl_spring.fit.json")).unwrap())
            .unwrap();
    let models = rep["models"].as_array().unwrap();
    assert_eq!(models.len(), 4);
    assert_eq!(
        (models[0]["verdict"]["status"].as_str(), models[0]["verdict"]["code"].as_u64()),
        (Some("failed"), Some(4))
    );
    assert!(
        models[0]["verdict"]["words"][0].as_str().unwrap().contains("max_steps"),
        "{}",
        models[0]["verdict"]
    );
    for m in &models[1..] {
        assert_ne!(m["verdict"]["status"], "failed", "{}", m["label"]);
        assert!(m["fit"]["rms"].as_f64().unwrap().is_finite());
    }
}
