//! Exit codes and the messages that go with them, shared by the sub-commands; and an
//! experiment file read with its `--set` assignments.

use std::process::ExitCode;
use stiction::Experiment;

/// Writing results failed (the folder is a file, not writable, the disk is full): exit 3.
pub fn write_failed(e: stiction::report::ReportError) -> ExitCode {
    eprintln!("error: writing results: {e}");
    ExitCode::from(3)
}

pub fn bad_input(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

/// An error about `file`, led by the file's name once (errors of reading and parsing
/// already name it; those of building a run do not).
pub fn in_file(file: &std::path::Path, e: impl std::fmt::Display) -> String {
    let (name, e) = (file.display().to_string(), e.to_string());
    if e.starts_with(&name) || e.contains(&format!("`{name}`")) {
        e
    } else {
        format!("{name}: {e}")
    }
}

/// An experiment file with `--set` assignments applied (errors without line numbers once
/// the document was changed).
pub fn load(file: &std::path::Path, set: &[String]) -> Result<Experiment, stiction::SpecError> {
    let e = Experiment::from_file(file)?;
    e.with_assignments(set).map_err(|e| stiction::SpecError { line: None, ..e })
}
