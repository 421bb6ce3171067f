//! The house rules, checked on the sources (ARCHITECTURE.md, "No loops"): no two modules
//! import each other, directly or around a ring, and no module of the library imports from a
//! layer above its own.

use crate::common::modgraph;

use std::path::{Path, PathBuf};

fn name(m: &[String]) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

fn crate_src(krate: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(krate).join("src")
}

#[test]
fn no_module_imports_another_that_imports_it_back() {
    let mut found = Vec::new();
    for krate in ["stiction", "stiction-cli", "stiction-py"] {
        let g = modgraph::read(&crate_src(krate));
        assert!(g.len() > 1 || krate != "stiction", "{krate}: no modules read");
        for c in modgraph::cycles(&g) {
            let mut s = format!(
                "{krate}: a loop through {}:",
                c.iter().map(|m| name(m)).collect::<Vec<_>>().join(", ")
            );
            for m in &c {
                for (t, p) in g[m].iter().filter(|(t, _)| c.contains(t)) {
                    s += &format!("\n    {} -> {}  (names {p})", name(m), name(t));
                }
            }
            found.push(s);
        }
    }
    assert!(found.is_empty(), "module loops:\n{}", found.join("\n"));
}

/// The library's layers, lowest first (ARCHITECTURE.md, "Layers"); modules on one rank
/// (`solve`, `model`) know nothing of each other.
const LAYERS: [&[&str]; 9] = [
    &["core"],
    &["solve", "model"],
    &["sim"],
    &["analysis"],
    &["scenario"],
    &["experiment"],
    &["identify"],
    &["report"],
    &[""],
];

fn rank(m: &[String]) -> usize {
    let top = m.first().map_or("", String::as_str);
    LAYERS
        .iter()
        .position(|l| l.contains(&top))
        .unwrap_or_else(|| panic!("module {top} is in no layer of LAYERS"))
}

#[test]
fn every_import_points_down_the_layers() {
    let g = modgraph::read(&crate_src("stiction"));
    let mut up = Vec::new();
    for (m, targets) in &g {
        for (t, p) in targets {
            let same_top = m.first() == t.first();
            if !same_top && !m.is_empty() && rank(t) >= rank(m) {
                up.push(format!("{} -> {}  (names {p})", name(m), name(t)));
            }
        }
    }
    assert!(up.is_empty(), "imports that do not point down the layers:\n{}", up.join("\n"));
}

#[test]
fn the_reader_sees_a_loop_and_follows_a_re_export() {
    let d = std::env::temp_dir().join(format!("stiction-modgraph-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("a")).unwrap();
    std::fs::write(d.join("lib.rs"), "mod a;\nmod b;\n").unwrap();
    // a re-exports its child's item: a user of `crate::a::Item` depends on a::inner, not on a
    std::fs::write(d.join("a/mod.rs"), "mod inner;\npub use inner::Item;\n// crate::b::Never in a comment\n")
        .unwrap();
    std::fs::write(d.join("a/inner.rs"), "pub struct Item;\nfn f() -> &'static str { \"crate::b::x\" }\n")
        .unwrap();
    std::fs::write(d.join("b.rs"), "use crate::a::Item;\n").unwrap();
    let g = modgraph::read(&d);
    let key = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
    assert!(g[&key("b")].contains_key(&key("a::inner")), "{g:?}");
    assert!(g[&key("a::inner")].is_empty() && g[&key("a")].is_empty(), "{g:?}");
    assert!(modgraph::cycles(&g).is_empty());
    // now inner uses b: the ring b -> a::inner -> b
    std::fs::write(d.join("a/inner.rs"), "pub struct Item;\nfn f() { crate::b::g() }\n").unwrap();
    let c = modgraph::cycles(&modgraph::read(&d));
    assert_eq!(c, vec![vec![key("a::inner"), key("b")]]);
    // a re-export from a sibling is an import: b re-exporting inner's item while inner uses b
    std::fs::write(d.join("b.rs"), "pub use crate::a::inner::Item;\npub fn g() {}\n").unwrap();
    let c = modgraph::cycles(&modgraph::read(&d));
    assert_eq!(c, vec![vec![key("a::inner"), key("b")]]);
}

/// What `report/` may name outside itself: the results it draws and writes (and the runs,
/// studies and fits it executes to get them), the recording interface it implements, the file
/// types it reads, parameter tables, units. No model, solver, analysis routine or scenario
/// build step: the report only draws (ARCHITECTURE.md, "Report only draws"). `sim` is its
/// facade (`Flow`, `Tee`, `column_names`), `scenario` its file reading and parsing.
const REPORT_MAY_NAME: [&str; 20] = [
    "core::units",
    "sim::recorder",
    "sim::solution",
    "sim",
    "analysis::sweep",
    "scenario",
    "scenario::spec",
    "scenario::built",
    "scenario::chart",
    "scenario::chart_boundaries",
    "scenario::data_file",
    "scenario::error",
    "scenario::files",
    "scenario::tables",
    "experiment",
    "experiment::result",
    "experiment::run",
    "experiment::study",
    "identify::fit",
    "identify::result",
];

#[test]
fn the_report_names_only_results_recorders_and_file_types() {
    let g = modgraph::read(&crate_src("stiction"));
    let mut bad = Vec::new();
    for (m, targets) in g.iter().filter(|(m, _)| m.first().is_some_and(|t| t == "report")) {
        for (t, p) in targets.iter().filter(|(t, _)| t.first().is_some_and(|t| t != "report")) {
            let n = name(t);
            // the analyses' result types live beside each analysis
            let ok = REPORT_MAY_NAME.contains(&n.as_str()) || n.starts_with("experiment::analyses::");
            if !ok {
                bad.push(format!("{} -> {n}  (names {p})", name(m)));
            }
        }
    }
    assert!(bad.is_empty(), "the report names what it should not compute with:\n{}", bad.join("\n"));
}
