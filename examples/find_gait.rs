//! Quick search for a walking parameter vector: uniform random search over
//! the box, then a (1+lambda) evolution strategy with a shrinking Gaussian
//! step around the best, all evaluated in parallel (rayon) in a fixed order
//! (deterministic for a seed). Prints the best at full round-trip
//! precision and writes it as a gait file.
//!
//! cargo run --release --example find_gait -- --random 2000 --gens 40 --seed 1 --tau1 narrow --out /tmp/gait.toml
use nepso::biped::{BipedConfig, BipedProblem};
use nepso::cpg::Tau1Range;
use nepso::optim::Problem;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use std::io::Write;

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let n_random: usize = arg(&args, "--random", 2000);
    let gens: usize = arg(&args, "--gens", 40);
    let lambda: usize = arg(&args, "--lambda", 16);
    let seed: u64 = arg(&args, "--seed", 1);
    let tau1: String = arg(&args, "--tau1", "narrow".to_string());
    let out: String = arg(&args, "--out", "/tmp/gait.toml".to_string());
    let config_path: String = arg(&args, "--config", String::new());
    let mut cfg: BipedConfig = if config_path.is_empty() {
        BipedConfig::default()
    } else {
        toml::from_str(&std::fs::read_to_string(&config_path)?)?
    };
    cfg.isolate = false;
    cfg.tau1_range = if tau1 == "paper" {
        Tau1Range::Paper
    } else {
        Tau1Range::Narrow
    };
    let prob = BipedProblem::new(cfg.clone())?;
    let (lo, hi) = (
        prob.bounds().lower().to_vec(),
        prob.bounds().upper().to_vec(),
    );
    let dim = lo.len();
    anyhow::ensure!(n_random >= 1, "--random must be >= 1");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let t0 = std::time::Instant::now();
    let xs: Vec<Vec<f64>> = (0..n_random)
        .map(|_| (0..dim).map(|i| rng.random_range(lo[i]..=hi[i])).collect())
        .collect();
    let evs = prob.evaluate_batch(&xs);
    let mut best = 0;
    let mut n28 = 0;
    let mut tags = std::collections::BTreeMap::new();
    let mut nonfinite = 0;
    for (i, e) in evs.iter().enumerate() {
        *tags
            .entry(e.tag.clone().unwrap_or_default())
            .or_insert(0usize) += 1;
        if !e.value.is_finite() {
            nonfinite += 1;
        }
        if e.tag.as_deref() == Some("eq28") {
            n28 += 1;
        }
        if e.value > evs[best].value {
            best = i;
        }
    }
    let mut bx = xs[best].clone();
    let mut bv = evs[best].value;
    let mut btag = evs[best].tag.clone();
    eprintln!("random phase tags: {tags:?}, non-finite values: {nonfinite}");
    let start: String = arg(&args, "--start", "random".to_string());
    if start.ends_with(".toml") {
        let file = nepso::experiment::param_file::read_params(std::path::Path::new(&start))?;
        bx = nepso::experiment::param_file::to_vector(prob.space(), &file.named)?;
        let e = prob.evaluate(&bx);
        bv = e.value;
        btag = e.tag;
        eprintln!("start: {start} {bv} {btag:?}");
    } else if start == "stand" {
        // A quiet standing vector (small amplitudes, no offsets, the middle
        // of the tau1 range): eq. 28 with fitness ~C_add, a foothold from
        // which the strategy climbs on eq. 28 instead of on falls.
        bx = stand_vector(&prob);
        let e = prob.evaluate(&bx);
        bv = e.value;
        btag = e.tag;
        eprintln!("start: stand vector {bv} {btag:?}");
    }
    eprintln!(
        "random {n_random}: best {bv} {btag:?}, {n28} reached eq28, {:?}",
        t0.elapsed()
    );
    let sigma: f64 = arg(&args, "--sigma", 0.1);
    let (bx, bv, btag) = climb(&prob, (bx, bv, btag), (gens, lambda, sigma), &mut rng, t0);
    write_params(&out, &cfg, &prob, &bx, bv, btag)?;
    eprintln!("wrote {out}");
    Ok(())
}

/// A quiet standing vector (small amplitudes, no offsets, the middle of the
/// tau1 range): eq. 28 with fitness ~C_add, a foothold from which the
/// strategy climbs on eq. 28 instead of on falls.
fn stand_vector(prob: &BipedProblem) -> Vec<f64> {
    prob.space()
        .specs()
        .iter()
        .map(|s| match s.name {
            "center_tau1" => 0.5 * (s.lower + s.upper),
            n if n.ends_with("_c") => s.lower + 0.05 * (s.upper - s.lower),
            n if n.starts_with("gamma") => 0.25,
            "knee_offset" => -0.1,
            "center_u01" => 0.5,
            _ => 0.0,
        })
        .collect()
}

/// The (1 + lambda) climb with a 1/5th-style step size: `gens` generations
/// of `lambda` Gaussian candidates around the best, the step grown on an
/// improvement and shrunk otherwise.
fn climb(
    prob: &BipedProblem,
    start: (Vec<f64>, f64, Option<String>),
    (gens, lambda, mut sigma): (usize, usize, f64),
    rng: &mut rand_chacha::ChaCha8Rng,
    t0: std::time::Instant,
) -> (Vec<f64>, f64, Option<String>) {
    let (mut bx, mut bv, mut btag) = start;
    let (lo, hi) = (
        prob.bounds().lower().to_vec(),
        prob.bounds().upper().to_vec(),
    );
    let dim = lo.len();
    let normal = Normal::new(0.0, 1.0).unwrap();
    for g in 0..gens {
        let cands: Vec<Vec<f64>> = (0..lambda)
            .map(|_| {
                (0..dim)
                    .map(|i| {
                        let w = hi[i] - lo[i];
                        (bx[i] + sigma * w * normal.sample(rng)).clamp(lo[i], hi[i])
                    })
                    .collect()
            })
            .collect();
        let evs = prob.evaluate_batch(&cands);
        let n28 = evs
            .iter()
            .filter(|e| e.tag.as_deref() == Some("eq28"))
            .count();
        let mut improved = false;
        for (c, e) in cands.iter().zip(&evs) {
            if e.value > bv {
                bv = e.value;
                bx = c.clone();
                btag = e.tag.clone();
                improved = true;
            }
        }
        sigma = if improved {
            (sigma * 1.3f64).min(0.3)
        } else {
            (sigma * 0.93f64).max(0.01)
        };
        eprintln!(
            "gen {g}: best {bv} {btag:?} sigma {sigma:.4}, {n28}/{lambda} candidates eq28, {:?}",
            t0.elapsed()
        );
    }
    (bx, bv, btag)
}

/// Write the best vector as a parameter file (`scenarios/gaits/*.toml`).
fn write_params(
    out: &str,
    cfg: &BipedConfig,
    prob: &BipedProblem,
    bx: &[f64],
    bv: f64,
    btag: Option<String>,
) -> anyhow::Result<()> {
    let names = prob.parameter_names();
    let mut f = std::fs::File::create(out)?;
    let cmd: Vec<String> = std::env::args().skip(1).collect();
    writeln!(
        f,
        "# Found by: cargo run --release --example find_gait -- {}",
        cmd.join(" ")
    )?;
    writeln!(f, "# fitness {bv} ({})", btag.unwrap_or_default())?;
    writeln!(
        f,
        "[biped]\n{}",
        toml::to_string(cfg)?.trim_end().replace("\n[", "\n[biped.")
    )?;
    writeln!(f, "\n[params]")?;
    for (n, v) in names.iter().zip(bx) {
        writeln!(f, "{n} = {v:?}")?;
    }
    Ok(())
}
