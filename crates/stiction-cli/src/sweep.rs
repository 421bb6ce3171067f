//! `stiction sweep FILE` and `stiction merge FILE`: a study or a chart, evaluated in parallel
//! (whole or one shard), and the shards joined.

use crate::exit::{bad_input, in_file, write_failed};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// A chart file (`[chart]`) or a study file (`[study]`).
enum SweepFile {
    Chart(stiction::scenario::chart::Chart),
    Study(Box<stiction::experiment::study::Study>),
}

fn sweep_file(file: &std::path::Path) -> Result<SweepFile, stiction::SpecError> {
    let text = stiction::scenario::read_text(file)?;
    if toml::from_str::<toml::Table>(&text).is_ok_and(|t| t.contains_key("study")) {
        Ok(SweepFile::Study(Box::new(stiction::experiment::study::Study::load(file)?)))
    } else {
        stiction::scenario::load_chart(file).map(SweepFile::Chart)
    }
}

#[derive(clap::Args)]
pub struct Args {
    /// The study or chart file (TOML).
    pub file: PathBuf,
    /// Output folder [default: out/<name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Evaluate only slice k of n (1-based, e.g. 3/8) for job arrays; join with `merge`.
    #[arg(long)]
    pub shard: Option<String>,
    /// No progress bar, no summary lines.
    #[arg(long)]
    pub quiet: bool,
}

pub fn main(a: Args) -> ExitCode {
    let Args { file, out, shard, quiet } = a;
    let shard = match shard.map(|s| stiction::analysis::sweep::Shard::parse(&s)).transpose() {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let progress = !quiet && std::io::stderr().is_terminal();
    let written = match sweep_file(&file) {
        Ok(SweepFile::Study(st)) => {
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&st.spec.study.name));
            stiction::report::study::sweep(&st, &out, shard, progress)
        }
        Ok(SweepFile::Chart(chart)) => {
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&chart.spec.chart.name));
            stiction::report::chart::sweep(&chart, &out, shard, progress)
        }
        Err(e) => return bad_input(in_file(&file, e)),
    };
    match written {
        Ok(files) => {
            if !quiet {
                for f in files {
                    println!("wrote {}", f.display());
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => write_failed(e),
    }
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// The chart file (TOML).
    pub file: PathBuf,
    /// Folder holding the shards [default: out/<chart name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn merge(a: MergeArgs) -> ExitCode {
    let MergeArgs { file, out } = a;
    let merged = match sweep_file(&file) {
        Ok(SweepFile::Study(st)) => {
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&st.spec.study.name));
            stiction::report::study::merge(&st, &out)
        }
        Ok(SweepFile::Chart(chart)) => {
            let out = out.unwrap_or_else(|| PathBuf::from("out").join(&chart.spec.chart.name));
            stiction::report::chart::merge(&chart, &out)
        }
        Err(e) => return bad_input(in_file(&file, e)),
    };
    match merged {
        Ok(files) => {
            for f in files {
                println!("wrote {}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => bad_input(e),
    }
}
