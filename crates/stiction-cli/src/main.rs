//! The `stiction` command line: a thin shell over the library (no numerics here).
//!
//! Exit codes: 0 success, 1 a run ended with a numerical failure status, 2 bad input, 3 the
//! results could not be written (file system).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod exit;
mod fit;
mod models;
mod new;
mod params;
mod plot;
mod reproduce;
mod run;
mod starter;
mod sweep;
mod validate;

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

#[derive(Subcommand)]
enum Command {
    /// Run an experiment file: data, a JSON summary and plots into the output folder.
    Run(run::Args),
    /// Evaluate a study file (any experiment over any of its parameters) or a chart file (a
    /// grid over the exact sampled-data map) in parallel.
    Sweep(sweep::Args),
    /// Join the shard files of a chart into exactly the unsharded result, and plot it.
    Merge(sweep::MergeArgs),
    /// Fit friction models (or a whole experiment) to measured data: a summary table, a JSON
    /// report, the fitted models and plots into the output folder.
    Fit(fit::Args),
    /// Re-plot columns of a saved CSV/TSV or Parquet file (a run's output, a study's table, a
    /// measurement) into a PNG or SVG.
    Plot(plot::Args),
    /// Run every shipped experiment, study, chart and fit and write an index of every figure
    /// with its source and the numbers it shows (OUT/index.md).
    Reproduce(reproduce::Args),
    /// Check an experiment file without running it.
    Validate(validate::Args),
    /// List every friction model (with its default parameters), controller and analysis.
    Models,
    /// List every parameter table (plants, inputs, controllers, compensators, sampling,
    /// actuator) with units, defaults and allowed ranges; with FILE, that run's parameters by
    /// path and value (the paths `--set` and `Experiment::with` take).
    Params(params::Args),
    /// Write a commented starter experiment `NAME.toml`.
    New(new::Args),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Run(a) => run::main(a),
        Command::Sweep(a) => sweep::main(a),
        Command::Merge(a) => sweep::merge(a),
        Command::Fit(a) => fit::main(a),
        Command::Plot(a) => plot::main(a),
        Command::Reproduce(a) => reproduce::main(a),
        Command::Validate(a) => validate::main(a),
        Command::Models => models::main(),
        Command::Params(a) => params::main(a),
        Command::New(a) => new::main(a),
    }
}
