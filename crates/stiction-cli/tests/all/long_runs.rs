//! Runs that would take minutes: `validate` and `run` estimate the work and warn, a
//! wall-clock budget ends the run with its own status, and off a terminal progress comes as
//! lines on stderr.

use std::process::Command;

const LONG: &str = r#"
[experiment]
name = "long"
t_end = 10.0
[plant]
type = "mass"
m = 1.0
[friction]
model = "coulomb"
[input]
type = "sine"
amplitude = 2.0
omega = 1.0
[solver]
method = "rk4"
h = 1e-8
max_wall_s = 1.5
[output]
interval = 0.001
"#;

fn write(tag: &str, text: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("stiction-long-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("long.toml"), text).unwrap();
    d
}

#[test]
fn validate_estimates_the_work_and_warns() {
    let d = write("validate", LONG);
    let o = Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["validate", d.join("long.toml").to_str().unwrap()])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}");
    assert!(
        out.contains("at least 1.00e9 fixed steps of h = 1e-8 s") && out.contains("solver.max_wall_s"),
        "{out}"
    );
    // an ordinary run gets no such warning
    let d = write("short", &LONG.replace("h = 1e-8", "h = 1e-3"));
    let o = Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["validate", d.join("long.toml").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&o.stdout).contains("expect minutes"));
}

#[test]
fn the_wall_clock_budget_ends_the_run_with_a_status_and_progress_lines_are_written() {
    let d = write("wall", LONG);
    let out = d.join("out");
    let started = std::time::Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["run", d.join("long.toml").to_str().unwrap(), "--out", out.to_str().unwrap()])
        .env("STICTION_PROGRESS_EVERY_S", "0.2")
        .output()
        .unwrap();
    let wall = started.elapsed().as_secs_f64();
    assert_eq!(o.status.code(), Some(1), "a spent budget is a numerical status");
    assert!(wall < 30.0, "took {wall} s");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("long.json")).unwrap()).unwrap();
    assert_eq!(json["status"]["name"], "wall_time", "{}", json["status"]);
    assert!(json["t_reached"].as_f64().unwrap() < 10.0);
    let err = String::from_utf8_lossy(&o.stderr);
    let lines = err.lines().filter(|l| l.starts_with("long: t = ") && l.contains("s left")).count();
    assert!(lines >= 2, "progress lines off a terminal: {err}");
    // --quiet: none
    let o = Command::new(env!("CARGO_BIN_EXE_stiction"))
        .args(["run", d.join("long.toml").to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
        .env("STICTION_PROGRESS_EVERY_S", "0.2")
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&o.stderr).contains("s left"));
}
