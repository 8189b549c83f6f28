//! `nepso gaits DIR...`: write the best gaits of biped search folders again
//! (`gaits/<method>-trajectory.csv` and `-gait.svg`/`.png`) from their
//! `best-params.csv`.

use anyhow::Result;
use nepso::experiment::gaits;
use std::path::PathBuf;

/// Arguments of `nepso gaits`.
#[derive(Debug, Clone, clap::Args)]
#[command(after_help = "\
The trajectory CSVs of the committed results folders are not in the \
repository: this command writes them, the same bytes `nepso run` wrote \
(the episode is deterministic). It also redraws the pictures beside them. \
Example: nepso gaits results/fig17-cpg-search results/paper-fit/fig17-cpg-search")]
pub struct GaitsArgs {
    /// Output folders of biped searches (`nepso run` or `nepso merge`),
    /// each with its `scenario.toml` (the robot) and `best-params.csv` (one
    /// best vector per method). Each method's vector is replayed once, and
    /// `DIR/gaits/<method>-trajectory.csv` (every 10th step) and
    /// `DIR/gaits/<method>-gait.svg`/`.png` are written (overwritten).
    #[arg(required = true, value_name = "RESULTS_FOLDER")]
    pub dirs: Vec<PathBuf>,
}

/// Run `nepso gaits`.
pub fn gaits(args: &GaitsArgs) -> Result<()> {
    for d in &args.dirs {
        let t0 = std::time::Instant::now();
        let written = gaits::rebuild(d)?;
        for p in &written {
            println!("wrote {}", p.display());
        }
        println!(
            "{}: {} gaits in {:.1} s",
            d.display(),
            written.len(),
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
