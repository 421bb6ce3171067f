//! `stiction models`: the registries listed (friction models, controllers, analyses).

use std::process::ExitCode;
use stiction::analyses;

pub fn main() -> ExitCode {
    println!("friction models ([friction] model = ...):\n");
    print!("{}", stiction::model::friction::registry::listing());
    println!("\ncontrollers and compensators ([controller] / [compensation] type = ...):\n");
    print!("{}", stiction::model::control::listing());
    println!("\nanalyses ([analysis.NAME]):\n");
    print!("{}", analyses::listing());
    ExitCode::SUCCESS
}
