//! Fuzz target: parse and build an experiment file from arbitrary bytes. Must never panic;
//! every input is either accepted or refused with a `SpecError`.
//!
//! `cargo fuzz run parse_build fuzz/corpus/parse_build` (from the repository root, with
//! cargo-fuzz installed). The corpus is also replayed by `tests/all/fuzz_corpus.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(src) = std::str::from_utf8(data) {
        let _ = stiction::Experiment::from_toml(src).and_then(|e| e.runs());
    }
});
