//! `txtmp`: batch use of txtmp from scene files.

mod args;
mod machine;
mod mesh_cmd;
mod quality_cmd;
mod quality_peer;
mod quality_plot;
mod quality_race;
mod quantize_cmd;
mod render_cmd;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Fast, accurate texture mapping on the CPU.
#[derive(Parser)]
#[command(name = "txtmp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    Mesh(mesh_cmd::MeshArgs),
    Quantize(quantize_cmd::QuantizeArgs),
    Convert(quantize_cmd::ConvertArgs),
    Quality(quality_cmd::QualityArgs),
    Render(render_cmd::RenderArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Mesh(args) => mesh_cmd::run(&args),
        Command::Quantize(args) => quantize_cmd::run_quantize(&args),
        Command::Convert(args) => quantize_cmd::run_convert(&args),
        Command::Quality(args) => quality_cmd::run(&args),
        Command::Render(args) => render_cmd::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("txtmp: error: {e}");
            ExitCode::FAILURE
        }
    }
}
