//! `nepso render`: trajectory CSVs (or folders of them) into gait pictures
//! and animated GIFs.

use anyhow::Context;
use nepso::biped::Trajectory;
use nepso::experiment::gaits;
use nepso::experiment::param_file::parse_config;
use nepso::plot::{animate, gait as still};
use std::path::PathBuf;

/// Arguments of `nepso render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Trajectory CSVs written by `nepso evaluate --trajectory` or by a run
    /// (`gaits/*-trajectory.csv`), or folders: every `*-trajectory.csv`
    /// below a folder is drawn.
    #[arg(required = true)]
    pub trajectory: Vec<PathBuf>,
    /// Output base name, for one CSV (default: the CSV's path without
    /// `.csv` and without a `-trajectory` suffix, plus `-gait`); `.svg` and
    /// `.png` are written.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Biped configuration TOML (a `[biped]` table or the bare fields; a
    /// scenario file works) whose sole size and y_stable the pictures use.
    /// Default: the `scenario.toml` of the run folder a CSV lies in
    /// (`RUN/gaits/X-trajectory.csv`), else the defaults.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Picture title (default: the CSV's path).
    #[arg(long)]
    pub title: Option<String>,
    /// Also write an animated GIF, `<base>.gif`: 20 frames per simulated
    /// second, played in real time.
    #[arg(long)]
    pub animate: bool,
    /// With `--animate`: write the GIF only, not the SVG and PNG.
    #[arg(long, requires = "animate")]
    pub no_still: bool,
}

/// Run `nepso render`.
pub fn render(args: &RenderArgs) -> anyhow::Result<()> {
    let mut csvs = Vec::new();
    for p in &args.trajectory {
        if p.is_dir() {
            let found = gaits::trajectories(p)?;
            anyhow::ensure!(
                !found.is_empty(),
                "{} holds no *-trajectory.csv",
                p.display()
            );
            csvs.extend(found);
        } else {
            csvs.push(p.clone());
        }
    }
    anyhow::ensure!(
        args.out.is_none() || csvs.len() == 1,
        "--out names one picture: give one trajectory CSV, not {}",
        csvs.len()
    );
    let fixed = match &args.config {
        Some(p) => Some(parse_config(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )?),
        None => None,
    };
    for csv in &csvs {
        let f = std::fs::File::open(csv).with_context(|| format!("opening {}", csv.display()))?;
        let traj = Trajectory::read_csv(std::io::BufReader::new(f))
            .with_context(|| format!("reading {}", csv.display()))?;
        let cfg = match &fixed {
            Some(c) => c.clone(),
            None => gaits::config_of(csv)?,
        };
        let base = match &args.out {
            Some(p) => p.clone(),
            None => gaits::picture_stem(csv),
        };
        let title = args
            .title
            .clone()
            .unwrap_or_else(|| csv.display().to_string());
        if !args.no_still {
            still::render_gait(&traj, &cfg.model, &base, &title)?;
            println!("wrote {}.svg and {}.png", base.display(), base.display());
        }
        if args.animate {
            let gif = nepso::plot::with_suffix(&base, "gif");
            let a = animate::animate_gait(&traj, &cfg, &gif, &title)?;
            println!(
                "wrote {} ({} frames, {:.0} kB)",
                gif.display(),
                a.frames,
                a.bytes as f64 / 1000.0
            );
        }
    }
    Ok(())
}
