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
