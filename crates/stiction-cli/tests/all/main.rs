//! Every integration test of the crate in one binary: one link instead of one per file
//! (ARCHITECTURE.md, "Tests"). Each file is a module; `common` holds the helpers.

mod charts;
mod cli;
mod cli_errors;
mod common;
mod experiments;
mod experiments_control;
mod experiments_sampled;
mod fit_cli;
mod long_runs;
mod replot_reproduce;
mod studies;
