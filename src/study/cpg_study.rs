//! The robot-readings study (`nepso cpg-study SCENARIO`): for each reading
//! of the unstated robot, simulation and fitness values, how easily a
//! vector stands, whether a short canonical PSO reaches eq. 28, and what the
//! paper's Table 12 does.
//!
//! The scenario is an ordinary biped scenario (its first method is the
//! short PSO, `experiment.runs` its seeds) plus a `[sweep]` table whose
//! readings are expanded by the sweep mechanism ([`expand_readings`]:
//! `[sweep.axes]` with `mode = "one_at_a_time"` or `"product"`, and
//! `[[sweep.cases]]`).
//!
//! Per reading:
//! * (a) `random_n` vectors drawn uniformly in the reading's box (the same
//!   unit-cube draws for every reading), the fraction that reaches eq. 28,
//!   and the wall time of that batch;
//! * (b) each seed's PSO run, stopped at the first generation whose best is
//!   in eq. 28 (its generation, 1-based) or after its budget;
//! * (c) Table 12 under every mapping of [`Table12Mapping`]: branch,
//!   fitness, torso_x, walks (eq. 28 and torso_x > 0.5 m).

use crate::biped::robustness::walks;
use crate::cpg::table12::Table12Mapping;
use crate::experiment::scenario::LoadedScenario;
use crate::experiment::setup::Experiment;
use crate::optim::Problem;
use crate::seed::{run_rng, SearchRng};
use anyhow::{bail, Context, Result};
use rand::{Rng, SeedableRng};
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

/// One reading: a name, its overrides (key path, TOML text) and the
/// scenario with them applied.
pub struct Reading {
    /// `base` or the axis value / case name.
    pub name: String,
    /// The overrides.
    pub fields: Vec<(String, String)>,
    /// The scenario with the overrides, parsed and validated.
    pub loaded: LoadedScenario,
}

/// Expand the `[sweep]` table of a scenario file into readings (`base`
/// first) with the sweep mechanism ([`super::sweep::expand_file`]: axes,
/// `mode`, `[[sweep.cases]]`); every reading is parsed and validated, so a
/// bad value is the scenario's usual error naming the field. A file
/// without `[sweep]` is the one reading `base`.
pub fn expand_readings(path: &Path) -> Result<Vec<Reading>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let table: toml::Table = text
        .parse()
        .with_context(|| format!("{}: not valid TOML", path.display()))?;
    if !table.contains_key("sweep") {
        return Ok(vec![Reading {
            name: "base".into(),
            fields: Vec::new(),
            loaded: LoadedScenario::from_text(path, text).map_err(anyhow::Error::from)?,
        }]);
    }
    let readings = super::sweep::expand_file(path).map_err(anyhow::Error::from)?;
    if readings.iter().any(|r| r.base != readings[0].base) {
        bail!("{}: the study takes one base scenario", path.display());
    }
    Ok(readings
        .into_iter()
        .map(|r| Reading {
            name: r.name,
            fields: r.fields,
            loaded: r.loaded,
        })
        .collect())
}

/// Table 12 under one mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct Table12Result {
    /// The mapping.
    pub mapping: &'static str,
    /// Evaluation tag.
    pub branch: String,
    /// Fitness.
    pub fitness: f64,
    /// Torso displacement (m), if measured.
    pub torso_x: Option<f64>,
    /// eq. 28 and torso_x > 0.5 m.
    pub walks: bool,
}

/// What the study measured for one reading.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingResult {
    /// Its name.
    pub name: String,
    /// Its overrides as `key=value; ...`.
    pub fields: String,
    /// Random vectors evaluated.
    pub random_n: usize,
    /// How many reached eq. 28.
    pub random_eq28: usize,
    /// Wall time of the random batch (s).
    pub random_secs: f64,
    /// Per PSO seed: the 1-based generation whose best first was in eq. 28.
    pub pso_first_eq28: Vec<Option<usize>>,
    /// Per PSO seed: the best fitness when the run stopped.
    pub pso_best: Vec<f64>,
    /// Episodes the PSO runs used.
    pub pso_episodes: usize,
    /// Wall time of the PSO runs (s).
    pub pso_secs: f64,
    /// Table 12 under each mapping, in [`Table12Mapping::ALL`] order.
    pub table12: Vec<Table12Result>,
}

/// Options of the study.
#[derive(Debug, Clone, Copy)]
pub struct StudyOptions {
    /// Random vectors per reading.
    pub random_n: usize,
    /// Seed of the unit-cube draws.
    pub random_seed: u64,
}

/// Run the study on one reading.
pub fn study_reading(r: &Reading, o: &StudyOptions) -> Result<ReadingResult> {
    let exp = Experiment::build(r.loaded.clone()).map_err(anyhow::Error::from)?;
    let problem = exp
        .problem
        .biped()
        .context("the study needs a biped scenario")?;
    let b = problem.bounds_ref();
    // (a) random vectors: the same unit-cube draws for every reading.
    let mut rng = SearchRng::seed_from_u64(o.random_seed);
    let xs: Vec<Vec<f64>> = (0..o.random_n)
        .map(|_| {
            (0..b.dim())
                .map(|i| {
                    let u: f64 = rng.random();
                    b.lower()[i] + u * (b.upper()[i] - b.lower()[i])
                })
                .collect()
        })
        .collect();
    let t0 = Instant::now();
    let evals = problem.evaluate_batch(&xs);
    let random_secs = t0.elapsed().as_secs_f64();
    let random_eq28 = evals
        .iter()
        .filter(|e| e.tag.as_deref() == Some("eq28"))
        .count();
    // (b) the short PSO, stopped at eq. 28.
    let s = exp.scenario();
    let method = s
        .methods
        .first()
        .context("the study needs one [[methods]]")?;
    let solver = &exp.solvers[0];
    let t1 = Instant::now();
    let mut first = Vec::new();
    let mut best = Vec::new();
    let mut episodes = 0;
    for run in 0..s.experiment.runs {
        let mut rng = run_rng(s.experiment.seed, &method.name, run as u64);
        let mut st = solver.init(problem.bounds(), problem.direction(), &mut rng);
        let mut hit = None;
        while !solver.is_done(&st) {
            let xs = solver.ask(&mut st, &mut rng);
            let ev = problem.evaluate_batch(&xs);
            solver.tell(&mut st, &ev, &mut rng);
            let p = &st.progress;
            if let Some(bs) = &p.best {
                if bs.evaluation.tag.as_deref() == Some("eq28") {
                    hit = Some(p.generation);
                    break;
                }
            }
        }
        episodes += st.progress.evaluations;
        first.push(hit);
        best.push(
            st.progress
                .best
                .as_ref()
                .map_or(f64::NAN, |b| b.evaluation.value),
        );
    }
    let pso_secs = t1.elapsed().as_secs_f64();
    // (c) Table 12 under each mapping (unchecked: values may leave the box).
    let table12 = Table12Mapping::ALL
        .iter()
        .map(|m| {
            let out = problem.nominal_outcome(&m.vector(problem.space()));
            Table12Result {
                mapping: m.name(),
                walks: walks(&out),
                branch: out.tag.clone(),
                fitness: out.value,
                torso_x: out.measurements.map(|m| m.torso_x),
            }
        })
        .collect();
    Ok(ReadingResult {
        name: r.name.clone(),
        fields: r
            .fields
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join("; "),
        random_n: o.random_n,
        random_eq28,
        random_secs,
        pso_first_eq28: first,
        pso_best: best,
        pso_episodes: episodes,
        pso_secs,
        table12,
    })
}

fn q(s: &str) -> String {
    if s.contains(',') || s.contains('"') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `readings.csv`: one row per reading. Wall-time columns are the only
/// ones that change between runs.
pub fn readings_csv(rows: &[ReadingResult]) -> String {
    let mut s = String::from(
        "reading,fields,random_n,random_eq28,random_eq28_rate,random_wall_s,\
         pso_runs,pso_reached_eq28,pso_first_eq28_generations,pso_best_fitness,pso_episodes,pso_wall_s,\
         table12_branch,table12_fitness,table12_torso_x,table12_walks,\
         table12_best_mapping,table12_best_branch,table12_best_fitness,table12_best_torso_x,table12_best_walks\n",
    );
    for r in rows {
        let reached = r.pso_first_eq28.iter().filter(|g| g.is_some()).count();
        let gens: Vec<String> = r
            .pso_first_eq28
            .iter()
            .map(|g| g.map_or("-".into(), |g| g.to_string()))
            .collect();
        let bests: Vec<String> = r.pso_best.iter().map(|v| format!("{v:.4}")).collect();
        let t = &r.table12[0];
        let best = r.table12.iter().fold(
            &r.table12[0],
            |a, b| if b.fitness > a.fitness { b } else { a },
        );
        let tx = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
        let _ = writeln!(
            s,
            "{},{},{},{},{:.4},{:.2},{},{},{},{},{},{:.1},{},{:.4},{},{},{},{},{:.4},{},{}",
            q(&r.name),
            q(&r.fields),
            r.random_n,
            r.random_eq28,
            r.random_eq28 as f64 / r.random_n.max(1) as f64,
            r.random_secs,
            r.pso_first_eq28.len(),
            reached,
            gens.join(" "),
            bests.join(" "),
            r.pso_episodes,
            r.pso_secs,
            t.branch,
            t.fitness,
            tx(t.torso_x),
            t.walks,
            best.mapping,
            best.branch,
            best.fitness,
            tx(best.torso_x),
            best.walks,
        );
    }
    s
}
