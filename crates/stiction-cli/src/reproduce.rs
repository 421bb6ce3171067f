//! `stiction reproduce`: every shipped file run, and the index of their figures.

use crate::exit::bad_input;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Output folder [default: out/reproduce].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The folder holding experiments/, studies/, charts/ and fits/ [default: .].
    #[arg(long)]
    pub from: Option<PathBuf>,
    /// Only these files (stems, comma separated), e.g. lugre_breakaway,ts_kp_friction.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

pub fn main(a: Args) -> ExitCode {
    let Args { out, from, only, quiet } = a;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join("reproduce"));
    match stiction::report::reproduce::run(&from.unwrap_or_else(|| PathBuf::from(".")), &out, &only, quiet) {
        Ok(o) => {
            for s in &o.statuses {
                println!("note: {s} (as shipped: see the index)");
            }
            for f in &o.failed {
                eprintln!("error: {f}");
            }
            println!("wrote {}", o.index.display());
            if o.failed.is_empty() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => bad_input(e),
    }
}
