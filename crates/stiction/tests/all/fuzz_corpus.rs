//! Replays the seed corpus of the `parse_build` fuzz target (fuzz/corpus/parse_build): every
//! input must be accepted or refused with an error, never panic. Crashes found by fuzzing are
//! added to the corpus and stay here as regression tests.

#[test]
fn fuzz_corpus_parses_or_is_refused_without_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fuzz/corpus/parse_build");
    let mut n = 0;
    let mut accepted = 0;
    for entry in std::fs::read_dir(dir).expect("corpus folder") {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        n += 1;
        let Ok(src) = std::str::from_utf8(&bytes) else { continue };
        let r = std::panic::catch_unwind(|| {
            stiction::Experiment::from_toml(src).and_then(|e| e.runs()).map(|runs| runs.len())
        });
        match r {
            Ok(Ok(_)) => accepted += 1,
            Ok(Err(e)) => assert!(!e.to_string().is_empty(), "{}: empty message", path.display()),
            Err(_) => panic!("{} panicked", path.display()),
        }
    }
    assert!(n >= 17, "corpus has {n} files");
    assert!(accepted >= 9, "the shipped experiments in the corpus parse ({accepted})");
}
