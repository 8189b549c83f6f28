//! The `nepso` command line: run the paper's experiments from scenario
//! files, resume, shard and merge them, and evaluate single gaits.

use clap::{Parser, Subcommand};
mod cli;

/// Reproduction of Kim, Lee & Lee: CPG parameter search for a biped robot
/// with nonparametric-estimation-based PSO (NEPSO).
///
/// Start with `nepso reproduce --quick` (every experiment, small), or
/// `nepso run scenarios/quick/table6-rosenbrock.toml`. Outputs go to
/// results/<scenario name>/ (curves.csv, summary.csv, convergence.svg/png).
#[derive(Debug, Parser)]
#[command(name = "nepso", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario (or a slice of it) and write its outputs.
    Run(cli::run::RunArgs),
    /// Run every reading of a sweep file and score it against the paper.
    Sweep(cli::sweep::SweepArgs),
    /// Join the output folders of slices into the files one run writes.
    Merge(cli::merge::MergeArgs),
    /// Run every scenario of scenarios/quick/ (--quick) or scenarios/.
    Reproduce(cli::reproduce::ReproduceArgs),
    /// List the scenario files.
    Scenarios(cli::inspect::ScenariosArgs),
    /// Validate scenario files without running them, or check a results
    /// folder's records and checkpoints (`--quarantine` moves bad ones aside).
    Check(cli::inspect::CheckArgs),
    /// Evaluate one CPG parameter vector on the biped.
    Evaluate(cli::evaluate::EvaluateArgs),
    /// Draw a trajectory written by `nepso evaluate`.
    Render(cli::render::RenderArgs),
    /// Write the best gaits again (trajectory CSVs and pictures) from best-params.csv.
    Gaits(cli::gaits::GaitsArgs),
    /// Add the robustness columns (R = 0.01, N = 20) to best-params.csv.
    Robustness(cli::robustness::RobustnessArgs),
    /// The robot-readings study: random-vector eq. 28 rate, short PSO, Table 12.
    CpgStudy(cli::cpg_study::CpgStudyArgs),
    /// Markdown tables (ranks, flags, cross-table) from results folders.
    Report(cli::report::ReportArgs),
}

fn main() {
    nepso::sandbox::restore_default_sigpipe();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => cli::run::run(a),
        Command::Sweep(a) => cli::sweep::sweep(a),
        Command::Merge(a) => cli::merge::merge(a),
        Command::Reproduce(a) => cli::reproduce::reproduce(a),
        Command::Scenarios(a) => cli::inspect::scenarios(a),
        Command::Check(a) => cli::inspect::check(a),
        Command::Evaluate(a) => cli::evaluate::evaluate(a),
        Command::Render(a) => cli::render::render(a),
        Command::Gaits(a) => cli::gaits::gaits(a),
        Command::Robustness(a) => cli::robustness::robustness(a),
        Command::CpgStudy(a) => cli::cpg_study::cpg_study(a),
        Command::Report(a) => cli::report::report(a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
