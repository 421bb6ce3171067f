//! The docs list every analysis (from the registry, so a new one without its rows fails here)
//! and every key of a study file.

fn doc(name: &str) -> String {
    std::fs::read_to_string(format!("{}/../../docs/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

#[test]
fn every_registered_analysis_has_its_section_row_and_its_summary_entry() {
    let (files, schema) = (doc("experiment-files.md"), doc("summary-schema.md"));
    assert!(stiction::analyses::ANALYSES.len() >= 10);
    for e in stiction::analyses::ANALYSES {
        assert!(
            files.contains(&format!("| `[analysis.{}]` |", e.name)),
            "experiment-files.md: no row for {}",
            e.name
        );
        assert!(schema.contains(&format!("- `{}`:", e.name)), "summary-schema.md: no entry for {}", e.name);
    }
}

#[test]
fn every_study_key_is_documented_and_accepted() {
    let studies = doc("studies.md");
    let keys = [
        "name",
        "description",
        "base",
        "variant",
        "sampling",
        "n",
        "seed",
        "metrics",
        "path",
        "values",
        "from",
        "to",
        "log",
        "plots",
        "formats",
    ];
    for k in keys {
        // `key`, `key = …` or `key (…)`
        let named = ["`", " ", "="].iter().any(|end| studies.contains(&format!("`{k}{end}")));
        assert!(named, "studies.md does not name `{k}`");
    }
    // and the file format takes each of them (unknown keys are refused, so none is stale)
    let base = format!("{}/../../experiments/coulomb_oscillator.toml", env!("CARGO_MANIFEST_DIR"));
    let text = format!(
        "[study]\nname = \"k\"\ndescription = \"d\"\nbase = \"{base}\"\nsampling = \"lhs\"\nn = 3\nseed = 1\n\
         metrics = [\"final.x\"]\n[[axis]]\npath = \"plant.m\"\nfrom = 1.0\nto = 2.0\nn = 3\nlog = true\n\
         [[axis]]\npath = \"friction.fs\"\nvalues = [1.0, 1.5]\n[output]\nplots = []\nformats = []\n"
    );
    stiction::experiment::study::Study::parse(&text, std::path::Path::new(".")).unwrap();
    let bad = text.replace("seed = 1", "seed = 1\nsede = 2");
    assert!(stiction::experiment::study::Study::parse(&bad, std::path::Path::new(".")).is_err());
}
