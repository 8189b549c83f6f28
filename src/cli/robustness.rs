//! `nepso robustness DIR...`: add the robustness columns to the
//! `best-params.csv` of CPG search folders.

use anyhow::Result;
use nepso::study::robust_columns;
use std::path::PathBuf;

/// Arguments of `nepso robustness`.
#[derive(Debug, Clone, clap::Args)]
pub struct RobustnessArgs {
    /// Output folders of biped searches (`nepso run` or `nepso merge`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// N, draws per best vector.
    #[arg(long, default_value_t = 20)]
    pub n: usize,
    /// R, the relative perturbation.
    #[arg(long, default_value_t = 0.01)]
    pub rel: f64,
}

/// Run `nepso robustness`.
pub fn robustness(args: &RobustnessArgs) -> Result<()> {
    anyhow::ensure!(
        args.rel.is_finite() && (0.0..=1.0).contains(&args.rel),
        "--rel {} must lie in [0, 1]",
        args.rel
    );
    anyhow::ensure!(args.n >= 1, "--n must be at least 1");
    for d in &args.dirs {
        let t0 = std::time::Instant::now();
        let text = robust_columns::add_robustness_columns(d, args.n, args.rel)?;
        print!("{text}");
        eprintln!(
            "wrote {}/best-params.csv ({:.1} s)",
            d.display(),
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
