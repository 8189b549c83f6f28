//! Stand-in for `nepso evaluate` / `nepso render` while the binary's
//! command table is on another branch: same arguments.
use clap::{Parser, Subcommand};
use nepso::cli::evaluate::{evaluate, EvaluateArgs};
use nepso::cli::render::{render, RenderArgs};

#[derive(Parser)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    Evaluate(EvaluateArgs),
    Render(RenderArgs),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().cmd {
        Cmd::Evaluate(a) => evaluate(&a),
        Cmd::Render(a) => render(&a),
    }
}
