//! The `stiction` command line: a thin shell over the library (no numerics here).

use clap::{Parser, Subcommand};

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
    /// List every friction model with a one-line description and its default parameters.
    Models,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Models => print!("{}", stiction::model::friction::registry::listing()),
    }
    Ok(())
}
