//! `stiction params [FILE]`: every parameter table, or one run's parameters by path.

use crate::exit::{bad_input, in_file, load};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// An experiment file.
    pub file: Option<PathBuf>,
    /// Override a value of the file: `--set friction.fs=1.2`.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// The `[[variant]]` to list (default: the base run).
    #[arg(long)]
    pub variant: Option<String>,
}

pub fn main(a: Args) -> ExitCode {
    let Args { file, set, variant } = a;
    let Some(file) = file else {
        print!("{}", stiction::scenario::tables::listing());
        println!("friction models: `stiction models`; analyses: [analysis.NAME], see `stiction models`");
        return ExitCode::SUCCESS;
    };
    let listed = load(&file, &set).and_then(|e| e.variant(variant.as_deref())).and_then(|e| e.parameters());
    match listed {
        Ok(params) => {
            for p in params {
                println!(
                    "{:<28} = {:<14} [{}] {}, allowed {}",
                    p.path,
                    p.value,
                    p.spec.unit,
                    p.spec.doc,
                    p.spec.interval()
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => bad_input(in_file(&file, e)),
    }
}
