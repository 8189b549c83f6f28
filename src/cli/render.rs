//! `nepso render`: trajectory CSVs (or folders of them) into gait pictures
//! and animated GIFs.

use super::evaluate::parse_config;
use crate::biped::{BipedConfig, Trajectory};
use crate::plot::{animate, gait as still};
use anyhow::Context;
use std::path::{Path, PathBuf};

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
            let before = csvs.len();
            find_trajectories(p, &mut csvs)?;
            anyhow::ensure!(
                csvs.len() > before,
                "{} holds no *-trajectory.csv",
                p.display()
            );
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
            None => run_config(csv)?,
        };
        let base = match &args.out {
            Some(p) => p.clone(),
            None => {
                let stem = csv
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or("trajectory");
                let stem = stem.strip_suffix("-trajectory").unwrap_or(stem);
                csv.with_file_name(format!("{stem}-gait"))
            }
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
            let gif = crate::plot::with_suffix(&base, "gif");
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

/// Every `*-trajectory.csv` below `dir`, in sorted order.
fn find_trajectories(dir: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for p in entries {
        if p.is_dir() {
            find_trajectories(&p, out)?;
        } else if p
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.ends_with("-trajectory.csv"))
        {
            out.push(p);
        }
    }
    Ok(())
}

/// The biped configuration of the run a gait CSV belongs to: the
/// `[biped]` table of `RUN/scenario.toml` for `RUN/gaits/X.csv`, else the
/// defaults.
fn run_config(csv: &Path) -> anyhow::Result<BipedConfig> {
    let scenario = csv
        .parent()
        .filter(|d| d.file_name().is_some_and(|n| n == "gaits"))
        .and_then(Path::parent)
        .map(|run| run.join("scenario.toml"));
    match scenario {
        Some(p) if p.is_file() => {
            let text =
                std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
            let v: toml::Table =
                toml::from_str(&text).with_context(|| format!("parsing {}", p.display()))?;
            match v.get("biped") {
                Some(_) => parse_config(&text)
                    .with_context(|| format!("the [biped] table of {}", p.display())),
                None => Ok(BipedConfig::default()),
            }
        }
        _ => Ok(BipedConfig::default()),
    }
}
