//! `stiction fit FILE`: the fit of each model, its table on stdout, its report and figures.

use crate::exit::{bad_input, write_failed};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The fit file (TOML: [fit], [data], [[model]]).
    pub file: PathBuf,
    /// Output folder [default: out/<fit name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No plots.
    #[arg(long)]
    pub no_plots: bool,
    /// No progress, no table.
    #[arg(long)]
    pub quiet: bool,
}

pub fn main(a: Args) -> ExitCode {
    let Args { file, out, no_plots, quiet } = a;
    let fit = match stiction::identify::Fit::from_file(&file) {
        Ok(f) => f,
        Err(e) => return bad_input(e),
    };
    let rep = match stiction::report::fit::run_with_progress(&fit, !quiet && std::io::stderr().is_terminal())
    {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(&rep.name));
    let files = match stiction::report::fit::write(&rep, &out, !no_plots) {
        Ok(f) => f,
        Err(e) => return write_failed(e),
    };
    if !quiet {
        print!("{}", stiction::report::fit::table(&rep));
        for f in files {
            println!("wrote {}", f.display());
        }
    }
    // a model that could not be fitted at all is a numerical failure (exit 1)
    if rep.models.iter().any(|m| m.verdict.code == 4) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
