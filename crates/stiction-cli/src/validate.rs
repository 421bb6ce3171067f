//! `stiction validate FILE`: an experiment file checked and built, not run.

use crate::exit::{bad_input, in_file, load};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The experiment file (TOML).
    pub file: PathBuf,
    /// Override a value of the file: `--set friction.fs=1.2`.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

pub fn main(a: Args) -> ExitCode {
    let Args { file, set } = a;
    match load(&file, &set).and_then(|e| e.runs()) {
        Ok(runs) => {
            for r in &runs {
                let sc = &r.scenario;
                println!("ok: {} ({} model, {} s)", sc.label, sc.friction_name, sc.t_end - sc.t0);
                for w in &sc.warnings {
                    println!("  warning: {w}");
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => bad_input(in_file(&file, e)),
    }
}
