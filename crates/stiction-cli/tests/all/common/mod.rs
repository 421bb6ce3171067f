//! Helpers for CLI tests: run the binary, read its CSV and JSON outputs.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Output;

/// Run `stiction` with `args`.
pub fn stiction(args: &[&str]) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_stiction")).args(args).output().expect("binary runs")
}

/// A fresh folder under the system temp dir.
pub fn temp_dir(tag: &str) -> PathBuf {
    // every test file runs in this one process: the counter keeps two files' tags apart
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("stiction-test-{tag}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Path of a shipped experiment.
pub fn experiment(name: &str) -> String {
    format!("{}/../../experiments/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// Run a shipped experiment into a temp folder; panics unless the exit code is 0.
pub fn run_experiment(name: &str) -> PathBuf {
    let out = temp_dir(name);
    let o = stiction(&["run", &experiment(name), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
    out
}

/// The JSON summary of run `label`.
pub fn summary(dir: &Path, label: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(format!("{label}.json"))).expect("summary written");
    serde_json::from_str(&text).expect("summary is JSON")
}

/// CSV of run `label`: header and columns.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn col(&self, name: &str) -> Vec<f64> {
        // the header carries units, `x [m]`
        let i = self
            .header
            .iter()
            .position(|h| stiction::scenario::data_file::header_is(h, name))
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

pub fn csv(dir: &Path, label: &str) -> Table {
    let text = std::fs::read_to_string(dir.join(format!("{label}.csv"))).expect("csv written");
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    Table { header, rows }
}

/// Assert a PNG was written and is non-trivial.
pub fn assert_png(dir: &Path, file: &str) {
    let bytes = std::fs::read(dir.join(file)).unwrap_or_else(|_| panic!("{file} missing"));
    assert!(bytes.len() > 5_000 && bytes.starts_with(b"\x89PNG"), "{file} is not a real PNG");
}
