//! The `stiction` binary as a user runs it.

use std::process::Command;

fn stiction(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_stiction")).args(args).output().expect("binary runs")
}

#[test]
fn models_lists_every_registered_model_with_its_defaults() {
    let out = stiction(&["models"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for e in stiction::model::friction::registry::MODELS {
        let line =
            text.lines().find(|l| l.starts_with(e.name)).unwrap_or_else(|| panic!("{} missing", e.name));
        assert!(line.contains(e.summary));
    }
    assert!(text.contains("sigma0   = 100000"), "LuGre Table I defaults shown");
    for (name, _) in stiction::model::control::LISTING {
        assert!(text.lines().any(|l| l.starts_with(name)), "controller {name} listed");
    }
}

#[test]
fn help_is_available() {
    let out = stiction(&["--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("models"));
}

#[test]
fn the_reference_doc_covers_every_controller_compensator_and_plant() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/experiment-files.md"))
        .unwrap();
    let plants = ["mass", "stick_slip_rig", "first_order_drive", "dc_motor", "kinematic"];
    let names = stiction::model::control::LISTING.iter().map(|(n, _)| *n).chain(plants);
    for name in names {
        assert!(doc.contains(&format!("| `{name}` |")), "docs/experiment-files.md has no row for `{name}`");
    }
}
