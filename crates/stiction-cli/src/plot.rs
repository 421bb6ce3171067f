//! `stiction plot DATA`: columns of a saved table drawn into a figure.

use crate::exit::{bad_input, write_failed};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The data file.
    pub data: PathBuf,
    /// Horizontal column [default: the first].
    #[arg(long)]
    pub x: Option<String>,
    /// A panel: a column, or columns separated by commas overlaid in one panel (repeat
    /// for more panels) [default: every numeric column, one panel each, at most 8].
    #[arg(long)]
    pub y: Vec<String>,
    /// Logarithmic horizontal axis.
    #[arg(long)]
    pub logx: bool,
    /// Logarithmic vertical axes.
    #[arg(long)]
    pub logy: bool,
    /// The figure (.png or .svg) [default: DATA's stem + "-plot.png" beside it].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn main(a: Args) -> ExitCode {
    let Args { data, x, y, logx, logy, out } = a;
    let r = stiction::report::replot::Replot { x, y, logx, logy, out };
    match stiction::report::replot::write(&data, &r) {
        Ok(p) => {
            println!("wrote {}", p.display());
            ExitCode::SUCCESS
        }
        Err(e @ stiction::report::ReportError::Unsupported(_)) => bad_input(e),
        Err(e) => write_failed(e),
    }
}
