//! `nepso cpg-study SCENARIO`: the robot-readings study
//! ([`nepso::study::cpg_study`]).

use anyhow::{Context, Result};
use nepso::study::cpg_study::{self, StudyOptions};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `nepso cpg-study`.
#[derive(Debug, Clone, clap::Args)]
pub struct CpgStudyArgs {
    /// A biped scenario with a `[sweep]` table (e.g.
    /// scenarios/cpg-study/readings.toml).
    pub scenario: PathBuf,
    /// Random vectors per reading.
    #[arg(long, default_value_t = 1000)]
    pub random: usize,
    /// Seed of the random vectors (the same draws for every reading).
    #[arg(long, default_value_t = 1)]
    pub random_seed: u64,
    /// Output folder (readings.csv).
    #[arg(long, default_value = "results/cpg-study")]
    pub out: PathBuf,
    /// Only the readings with these names (repeatable); default all.
    #[arg(long)]
    pub only: Vec<String>,
    /// List the readings and stop.
    #[arg(long)]
    pub list: bool,
}

/// Run `nepso cpg-study`.
pub fn cpg_study(args: &CpgStudyArgs) -> Result<()> {
    let readings = cpg_study::expand_readings(&args.scenario)?;
    if args.list {
        for r in &readings {
            let f: Vec<String> = r.fields.iter().map(|(k, v)| format!("{k}={v}")).collect();
            println!("{}\t{}", r.name, f.join("; "));
        }
        return Ok(());
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let path = args.out.join("readings.csv");
    let opts = StudyOptions {
        random_n: args.random,
        random_seed: args.random_seed,
    };
    let t0 = Instant::now();
    let mut rows = Vec::new();
    for r in &readings {
        if !args.only.is_empty() && !args.only.contains(&r.name) {
            continue;
        }
        let row = cpg_study::study_reading(r, &opts)?;
        eprintln!(
            "{}: random eq28 {}/{} ({:.1} s), PSO first eq28 {:?} ({:.0} s), table12 {} {:.3}",
            row.name,
            row.random_eq28,
            row.random_n,
            row.random_secs,
            row.pso_first_eq28,
            row.pso_secs,
            row.table12[0].branch,
            row.table12[0].fitness
        );
        rows.push(row);
        std::fs::write(&path, cpg_study::readings_csv(&rows))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    eprintln!(
        "wrote {} ({} readings, {:.0} s)",
        path.display(),
        rows.len(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
