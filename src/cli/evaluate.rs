//! `nepso evaluate`: one parameter vector through one episode.

use anyhow::Context;
use nepso::biped::robustness::{self, PerturbSpec};
use nepso::biped::{BipedProblem, Trajectory};
use nepso::experiment::param_file::{self, parse_config, to_vector, ParamFile};
use nepso::plot::{animate, gait as render};
use std::path::PathBuf;

/// Arguments of `nepso evaluate`.
#[derive(Debug, clap::Args)]
pub struct EvaluateArgs {
    /// A parameter file: TOML with a `[params]` table of named values (and
    /// optionally a `[biped]` table), or CSV (a header of names and one row
    /// of values, or `name,value` rows), or a search's `best-params.csv`
    /// (with `--method`).
    pub params: PathBuf,
    /// With a search's `best-params.csv` as PARAMS: the method whose best
    /// vector to evaluate (the robot is the search's, from the
    /// `scenario.toml` beside it).
    #[arg(long)]
    pub method: Option<String>,
    /// A biped configuration TOML (a `[biped]` table, or the bare fields);
    /// replaces the `[biped]` table of the parameter file.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Write the trajectory (time, torso and feet positions, joint anchors,
    /// angles and targets, contact count) as CSV.
    #[arg(long)]
    pub trajectory: Option<PathBuf>,
    /// Keep every N-th step in the trajectory CSV.
    #[arg(long, default_value_t = 10)]
    pub every: usize,
    /// Also draw the gait to `<PICTURE>.svg` and `<PICTURE>.png`.
    #[arg(long)]
    pub picture: Option<PathBuf>,
    /// With `--picture`: also animate the gait into `<PICTURE>.gif`.
    #[arg(long, requires = "picture")]
    pub animate: bool,
    /// Evaluate parameters that lie outside their ranges (e.g. the paper's
    /// Table 12) instead of refusing them.
    #[arg(long)]
    pub unchecked: bool,
    /// Also replay N perturbed copies: every parameter multiplied by
    /// (1 + R N(0, 1)) and clipped to its range, evaluated in parallel
    /// (sandboxed unless the configuration says `isolate = false`).
    /// N is 1 to 10000 (each copy is an episode); a progress bar shows the
    /// copies done when stderr is a terminal.
    #[arg(long, value_name = "N")]
    pub perturb: Option<usize>,
    /// R of `--perturb`.
    #[arg(long, default_value_t = 0.01, value_name = "R")]
    pub rel: f64,
    /// Seed of the `--perturb` draws (the same seed gives the same draws).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write one row per `--perturb` draw (draw, branch, fitness, torso_x,
    /// walks, the perturbed parameters) to this CSV.
    #[arg(long, value_name = "CSV")]
    pub perturb_csv: Option<PathBuf>,
}

/// A progress bar over the `n` copies of `--perturb`, on stderr when it
/// is a terminal (hidden otherwise, so logs and pipes stay clean).
fn copies_bar(n: usize) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:28.cyan/blue}] {pos}/{len} perturbed copies, {eta} left",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar
}

/// Run `nepso evaluate`.
pub fn evaluate(args: &EvaluateArgs) -> anyhow::Result<()> {
    let ParamFile {
        named,
        config: file_cfg,
    } = param_file::read_any(&args.params, args.method.as_deref())?;
    let cfg = match &args.config {
        Some(p) => parse_config(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )?,
        None => file_cfg.unwrap_or_default(),
    };
    let problem = BipedProblem::new(cfg)?;
    let spec = args.perturb.map(|n| PerturbSpec {
        n,
        rel: args.rel,
        seed: args.seed,
    });
    // Before the nominal episode: a bad --perturb should not wait for it.
    if let Some(spec) = &spec {
        spec.check().map_err(|(field, msg)| {
            let flag = if field == "n" { "--perturb" } else { "--rel" };
            anyhow::anyhow!("{flag}: {msg}")
        })?;
    }
    let x = to_vector(problem.space(), &named)?;
    if let Err(msg) = problem.space().check(&x) {
        if args.unchecked {
            println!("warning: {msg} (evaluated anyway: --unchecked)");
        } else {
            anyhow::bail!("{msg}; pass --unchecked to evaluate it anyway");
        }
    }
    let mut traj = Trajectory::default();
    let want_traj = args.trajectory.is_some() || args.picture.is_some();
    let t0 = std::time::Instant::now();
    let o = problem.outcome_in_process(&x, want_traj.then_some(&mut traj));
    let wall = t0.elapsed().as_secs_f64();
    print_outcome(&o, wall);
    if let Some(spec) = spec {
        perturbed(args, &problem, &x, spec)?;
    }
    if let Some(p) = &args.trajectory {
        let f = std::fs::File::create(p).with_context(|| format!("creating {}", p.display()))?;
        traj.write_csv(std::io::BufWriter::new(f), args.every)?;
        println!("trajectory   {}", p.display());
    }
    if let Some(p) = &args.picture {
        pictures(args, &problem, &traj, &o, p)?;
    }
    Ok(())
}

/// The nominal episode's measurements, branch and fitness.
fn print_outcome(o: &nepso::biped::Outcome, wall: f64) {
    if let Some(m) = &o.measurements {
        println!("torso_x      {:.6} m", m.torso_x);
        println!("left_foot_x  {:.6} m", m.left_foot_x);
        println!("right_foot_x {:.6} m", m.right_foot_x);
        println!("torso_z      {:.6} m", m.torso_z);
        println!("s_max        {:.6} m", m.s_max);
        println!("t_f          {:.3} s", m.t_f);
        println!("stayed_up    {}", m.stayed_up);
    }
    if let Some(e) = &o.error {
        println!("failure      {e}");
    }
    println!("branch       {}", o.tag);
    println!("fitness      {:?}", o.value);
    println!("wall time    {wall:.3} s");
}

/// `--perturb`: the copies' summary (and `--perturb-csv`).
fn perturbed(
    args: &EvaluateArgs,
    problem: &BipedProblem,
    x: &[f64],
    spec: PerturbSpec,
) -> anyhow::Result<()> {
    let n = spec.n;
    let t0 = std::time::Instant::now();
    let bar = copies_bar(n);
    let rep = robustness::replay_with(problem, x, &spec, &|| bar.inc(1));
    bar.finish_and_clear();
    let s = rep.summary();
    println!(
        "perturbed    {n} copies, R = {}, seed {} ({:.3} s)",
        args.rel,
        args.seed,
        t0.elapsed().as_secs_f64()
    );
    println!(
        "eq28         {} of {} ({:.3})",
        s.eq28,
        s.n,
        s.eq28_fraction()
    );
    println!(
        "walk         {} of {} ({:.3}) (eq28 and torso_x > 0.5 m)",
        s.walks,
        s.n,
        s.walk_fraction()
    );
    println!(
        "fitness      min {:?} median {:?} max {:?}",
        s.min, s.median, s.max
    );
    if let Some(p) = &args.perturb_csv {
        std::fs::write(p, robustness::replay_csv(&problem.parameter_names(), &rep))
            .with_context(|| format!("writing {}", p.display()))?;
        println!("draws        {}", p.display());
    }
    Ok(())
}

/// `--picture` (and `--animate`): the gait's pictures.
fn pictures(
    args: &EvaluateArgs,
    problem: &BipedProblem,
    traj: &Trajectory,
    o: &nepso::biped::Outcome,
    p: &std::path::Path,
) -> anyhow::Result<()> {
    let title = format!(
        "{}: {} fitness {:.3}",
        args.params
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or("gait"),
        o.tag,
        o.value
    );
    render::render_gait(traj, &problem.config().model, p, &title)?;
    println!("picture      {}.svg / .png", p.display());
    if args.animate {
        let gif = nepso::plot::with_suffix(p, "gif");
        let a = animate::animate_gait(traj, problem.config(), &gif, &title)?;
        println!("animation    {} ({} frames)", gif.display(), a.frames);
    }
    Ok(())
}
