//! `stiction new NAME`: a commented starter experiment written as `NAME.toml`.

use crate::exit::bad_input;
use crate::starter;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Experiment name (file `NAME.toml` in the current folder).
    pub name: String,
    /// Overwrite an existing file.
    #[arg(long)]
    pub force: bool,
}

pub fn main(a: Args) -> ExitCode {
    let Args { name, force } = a;
    // NAME is also the experiment's name (a file stem of its outputs): a plain name,
    // written into the current folder; no path through `..` or elsewhere
    if let Err(e) = stiction::scenario::error::check_stem("NAME", &name) {
        return bad_input(format!("{e}; `stiction new` writes NAME.toml into the current folder"));
    }
    let path = PathBuf::from(format!("{name}.toml"));
    if path.exists() && !force {
        return bad_input(format!("{} exists (use --force to overwrite)", path.display()));
    }
    match std::fs::write(&path, starter::text(&name)) {
        Ok(()) => {
            println!("wrote {}; run it with `stiction run {}`", path.display(), path.display());
            ExitCode::SUCCESS
        }
        Err(e) => bad_input(format!("{}: {e}", path.display())),
    }
}
