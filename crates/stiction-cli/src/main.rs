//! The `stiction` command line: a thin shell over the library (no numerics here).
//!
//! Exit codes: 0 success, 1 a run ended with a numerical failure status, 2 bad input, 3 the
//! results could not be written (file system).

use clap::{Parser, Subcommand, ValueEnum};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use stiction::{analyses, Experiment};

mod starter;

#[derive(Parser)]
#[command(
    name = "stiction",
    version,
    about = "Friction in feedback-controlled drives: models, exact simulation, analysis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Csv,
    Parquet,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum PlotFormat {
    Png,
    Svg,
}

#[derive(Subcommand)]
enum Command {
    /// Run an experiment file: data, a JSON summary and plots into the output folder.
    Run {
        /// The experiment file (TOML).
        file: PathBuf,
        /// Output folder [default: out/<experiment name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Data format(s), overriding the file's `output.formats` (repeatable).
        #[arg(long, value_enum)]
        format: Vec<Format>,
        /// Plot format(s), overriding the file's `output.plots` (repeatable).
        #[arg(long, value_enum)]
        plot: Vec<PlotFormat>,
        /// Draw no figures, whatever the file's `output.plots` (data and JSON only; rendering
        /// is most of the time of a short run).
        #[arg(long, conflicts_with = "plot")]
        no_plots: bool,
        /// No progress bar, no summary lines.
        #[arg(long)]
        quiet: bool,
        /// Override a value of the file: `--set friction.fs=1.2 --set solver.rtol=1e-10`.
        #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
        set: Vec<String>,
    },
    /// Evaluate a study file (any experiment over any of its parameters) or a chart file (a
    /// grid over the exact sampled-data map) in parallel.
    Sweep {
        /// The study or chart file (TOML).
        file: PathBuf,
        /// Output folder [default: out/<name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Evaluate only slice k of n (1-based, e.g. 3/8) for job arrays; join with `merge`.
        #[arg(long)]
        shard: Option<String>,
        /// No progress bar, no summary lines.
        #[arg(long)]
        quiet: bool,
    },
    /// Join the shard files of a chart into exactly the unsharded result, and plot it.
    Merge {
        /// The chart file (TOML).
        file: PathBuf,
        /// Folder holding the shards [default: out/<chart name>].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Fit friction models (or a whole experiment) to measured data: a summary table, a JSON
    /// report, the fitted models and plots into the output folder.
    Fit {
        /// The fit file (TOML: [fit], [data], [[model]]).
        file: PathBuf,
        /// Output folder [default: out/<fit name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// No plots.
        #[arg(long)]
        no_plots: bool,
        /// No progress, no table.
        #[arg(long)]
        quiet: bool,
    },
    /// Re-plot columns of a saved CSV/TSV or Parquet file (a run's output, a study's table, a
    /// measurement) into a PNG or SVG.
    Plot {
        /// The data file.
        data: PathBuf,
        /// Horizontal column [default: the first].
        #[arg(long)]
        x: Option<String>,
        /// A panel: a column, or columns separated by commas overlaid in one panel (repeat
        /// for more panels) [default: every numeric column, one panel each, at most 8].
        #[arg(long)]
        y: Vec<String>,
        /// Logarithmic horizontal axis.
        #[arg(long)]
        logx: bool,
        /// Logarithmic vertical axes.
        #[arg(long)]
        logy: bool,
        /// The figure (.png or .svg) [default: DATA's stem + "-plot.png" beside it].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run every shipped experiment, study, chart and fit and write an index of every figure
    /// with its source and the numbers it shows (OUT/index.md).
    Reproduce {
        /// Output folder [default: out/reproduce].
        #[arg(long)]
        out: Option<PathBuf>,
        /// The folder holding experiments/, studies/, charts/ and fits/ [default: .].
        #[arg(long)]
        from: Option<PathBuf>,
        /// Only these files (stems, comma separated), e.g. lugre_breakaway,ts_kp_friction.
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// No progress lines.
        #[arg(long)]
        quiet: bool,
    },
    /// Check an experiment file without running it.
    Validate {
        /// The experiment file (TOML).
        file: PathBuf,
        /// Override a value of the file: `--set friction.fs=1.2`.
        #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
        set: Vec<String>,
    },
    /// List every friction model (with its default parameters), controller and analysis.
    Models,
    /// List every parameter table (plants, inputs, controllers, compensators, sampling,
    /// actuator) with units, defaults and allowed ranges; with FILE, that run's parameters by
    /// path and value (the paths `--set` and `Experiment::with` take).
    Params {
        /// An experiment file.
        file: Option<PathBuf>,
        /// Override a value of the file: `--set friction.fs=1.2`.
        #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
        set: Vec<String>,
        /// The `[[variant]]` to list (default: the base run).
        #[arg(long)]
        variant: Option<String>,
    },
    /// Write a commented starter experiment `NAME.toml`.
    New {
        /// Experiment name (file `NAME.toml` in the current folder).
        name: String,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
}

/// Writing results failed (the folder is a file, not writable, the disk is full): exit 3.
fn write_failed(e: stiction::report::ReportError) -> ExitCode {
    eprintln!("error: writing results: {e}");
    ExitCode::from(3)
}

fn bad_input(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

/// An error about `file`, led by the file's name once (errors of reading and parsing
/// already name it; those of building a run do not).
fn in_file(file: &std::path::Path, e: impl std::fmt::Display) -> String {
    let (name, e) = (file.display().to_string(), e.to_string());
    if e.starts_with(&name) || e.contains(&format!("`{name}`")) {
        e
    } else {
        format!("{name}: {e}")
    }
}

/// An experiment file with `--set` assignments applied (errors without line numbers once
/// the document was changed).
fn load(file: &std::path::Path, set: &[String]) -> Result<Experiment, stiction::SpecError> {
    let e = Experiment::from_file(file)?;
    e.with_assignments(set).map_err(|e| stiction::SpecError { line: None, ..e })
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
    if let Some(p) = s.analysis.get::<analyses::PeriodResult>() {
        let c = &p.steady;
        println!(
            "  period {:.9} s over {} steady cycles ({} transient discarded{}), amplitude {:.6}",
            c.period_s,
            c.cycles,
            c.discarded,
            if c.converged { "" } else { "; NOT converged" },
            p.amplitude
        );
    }
    if let Some(b) = s.analysis.get::<analyses::BreakawayResult>() {
        println!(
            "  break-away at t = {:.6} s: applied {:.6}, friction {:.6}",
            b.t, b.applied_force, b.friction_force
        );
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Models => {
            println!("friction models ([friction] model = ...):\n");
            print!("{}", stiction::model::friction::registry::listing());
            println!("\ncontrollers and compensators ([controller] / [compensation] type = ...):\n");
            print!("{}", stiction::model::control::listing());
            println!("\nanalyses ([analysis.NAME]):\n");
            print!("{}", analyses::listing());
            ExitCode::SUCCESS
        }
        Command::Params { file: None, .. } => {
            print!("{}", stiction::scenario::tables::listing());
            println!("friction models: `stiction models`; analyses: [analysis.NAME], see `stiction models`");
            ExitCode::SUCCESS
        }
        Command::Params { file: Some(file), set, variant } => {
            let listed =
                load(&file, &set).and_then(|e| e.variant(variant.as_deref())).and_then(|e| e.parameters());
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
        Command::New { name, force } => {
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
        Command::Sweep { file, out, shard, quiet } => {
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
        Command::Merge { file, out } => {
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
        Command::Plot { data, x, y, logx, logy, out } => {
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
        Command::Reproduce { out, from, only, quiet } => {
            let out = out.unwrap_or_else(|| PathBuf::from("out").join("reproduce"));
            match stiction::report::reproduce::run(
                &from.unwrap_or_else(|| PathBuf::from(".")),
                &out,
                &only,
                quiet,
            ) {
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
        Command::Fit { file, out, no_plots, quiet } => {
            let fit = match stiction::identify::Fit::from_file(&file) {
                Ok(f) => f,
                Err(e) => return bad_input(e),
            };
            let rep = match stiction::report::fit::run_with_progress(
                &fit,
                !quiet && std::io::stderr().is_terminal(),
            ) {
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
        Command::Validate { file, set } => match load(&file, &set).and_then(|e| e.runs()) {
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
        },
        Command::Run { file, out, format, plot, no_plots, quiet, set } => {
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
            if let Err(e) =
                stiction::scenario::spec::check_parquet("--format", formats.as_deref().unwrap_or(&[]))
            {
                return bad_input(e);
            }
            let opts = stiction::report::RunOptions {
                out_dir,
                formats,
                plots: (no_plots || !plot.is_empty()).then(|| {
                    plot.iter()
                        .map(|p| if matches!(p, PlotFormat::Png) { Plot::Png } else { Plot::Svg })
                        .collect()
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
    }
}
