//! `stiction run FILE`: the runs of an experiment file, their data, summaries and figures, and a
//! summary line per run on stdout.

use crate::exit::{bad_input, in_file, load, write_failed};
use clap::ValueEnum;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Clone, Copy, ValueEnum)]
pub enum Format {
    Csv,
    Parquet,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum PlotFormat {
    Png,
    Svg,
}

/// The run's summary lines: status, events, analyses, warnings, files. A warning already
/// printed for an earlier run of the same invocation (`said`) is not repeated: variants of
/// one experiment share most of their parameters (the JSON of each run keeps all of them).
fn print_summary(s: &stiction::RunResult, said: &mut std::collections::HashSet<String>) {
    println!(
        "{}: {} at t = {} ({} steps, {} events, {:.3} s)",
        s.run,
        s.status.name(),
        s.t_reached,
        s.stats.accepted_steps,
        s.events.count,
        s.stats.wall_s
    );
    if !s.events.by_kind.is_empty() {
        let kinds: Vec<String> = s.events.by_kind.iter().map(|(k, n)| format!("{n} {k}")).collect();
        println!("  events: {}", kinds.join(", "));
    }
    // each analysis's own line, then those that could not be computed
    for line in s.analysis.0.iter().filter_map(|e| e.summary.as_ref()) {
        println!("  {line}");
    }
    for e in &s.analysis.0 {
        if let Some(why) = e.json.get("unavailable") {
            println!("  {}: unavailable ({})", e.name, why.as_str().unwrap_or_default());
        }
    }
    for w in &s.warnings {
        if said.insert(w.clone()) {
            println!("  warning: {w}");
        }
    }
    for f in &s.files {
        println!("  wrote {f}");
    }
}

#[derive(clap::Args)]
pub struct Args {
    /// The experiment file (TOML).
    pub file: PathBuf,
    /// Output folder [default: out/<experiment name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Data format(s), overriding the file's `output.formats` (repeatable).
    #[arg(long, value_enum)]
    pub format: Vec<Format>,
    /// Plot format(s), overriding the file's `output.plots` (repeatable).
    #[arg(long, value_enum)]
    pub plot: Vec<PlotFormat>,
    /// Draw no figures, whatever the file's `output.plots` (data and JSON only; rendering
    /// is most of the time of a short run).
    #[arg(long, conflicts_with = "plot")]
    pub no_plots: bool,
    /// No progress bar, no summary lines.
    #[arg(long)]
    pub quiet: bool,
    /// Override a value of the file: `--set friction.fs=1.2 --set solver.rtol=1e-10`.
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
}

pub fn main(a: Args) -> ExitCode {
    let Args { file, out, format, plot, no_plots, quiet, set } = a;
    let mut runs = match load(&file, &set).and_then(|e| e.runs()) {
        Ok(r) => r,
        Err(e) => return bad_input(in_file(&file, e)),
    };
    let out_dir = out.unwrap_or_else(|| PathBuf::from("out").join(&runs[0].scenario.name));
    use stiction::scenario::spec::{DataFormat, PlotFormat as Plot};
    let data = |f: &Format| match f {
        Format::Csv => DataFormat::Csv,
        Format::Parquet => DataFormat::Parquet,
        Format::Json => DataFormat::Json,
    };
    let formats: Option<Vec<DataFormat>> = (!format.is_empty()).then(|| {
        let mut f: Vec<DataFormat> = format.iter().map(data).collect();
        if !f.contains(&DataFormat::Json) {
            f.push(DataFormat::Json); // the summary is always written
        }
        f
    });
    if let Err(e) = stiction::scenario::spec::check_parquet("--format", formats.as_deref().unwrap_or(&[])) {
        return bad_input(e);
    }
    let opts = stiction::report::RunOptions {
        out_dir,
        formats,
        plots: (no_plots || !plot.is_empty()).then(|| {
            plot.iter().map(|p| if matches!(p, PlotFormat::Png) { Plot::Png } else { Plot::Svg }).collect()
        }),
        progress: match (quiet, std::io::stderr().is_terminal()) {
            (true, _) => stiction::report::recorders::ProgressMode::Off,
            (false, true) => stiction::report::recorders::ProgressMode::Bar,
            (false, false) => stiction::report::recorders::ProgressMode::Lines(
                std::env::var("STICTION_PROGRESS_EVERY_S")
                    .ok()
                    .and_then(|v| v.parse().ok())
                    .filter(|s: &f64| *s > 0.0)
                    .unwrap_or(stiction::report::recorders::LINE_EVERY_S),
            ),
        },
    };
    let summaries = match stiction::report::execute(&mut runs, &opts) {
        Ok(s) => s,
        Err(e @ stiction::report::ReportError::Unsupported(_)) => return bad_input(e),
        Err(e) => return write_failed(e),
    };
    let mut failed = false;
    let mut said = std::collections::HashSet::new();
    for s in &summaries {
        failed |= !s.status.is_success();
        if !quiet {
            print_summary(s, &mut said);
        }
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
