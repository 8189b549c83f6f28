//! The `[sweep]` table: which readings a sweep runs, on which base
//! scenarios, with which seed block, and which of the paper's claims it
//! checks.

use crate::experiment::scenario::Seeding;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How the axes combine into readings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SweepMode {
    /// Every combination of the axes' values (the cartesian product).
    #[default]
    Product,
    /// Each value of each axis alone, every other field at the base.
    OneAtATime,
}

/// One of the paper's qualitative claims, checked for every reading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "snake_case")]
pub enum Claim {
    /// `method` has the best mean of the `among` methods on `base`.
    Best {
        /// Column name in `readings.csv`.
        name: String,
        /// The base scenario (its key in `[sweep.bases]`, or `self`).
        base: String,
        /// The method label claimed best.
        method: String,
        /// The method labels compared (all methods of the base if empty).
        #[serde(default)]
        among: Vec<String>,
    },
    /// Every one of `methods` has a mean below `threshold` on `base`.
    Solved {
        /// Column name in `readings.csv`.
        name: String,
        /// The base scenario.
        base: String,
        /// The method labels that must have solved it.
        methods: Vec<String>,
        /// The threshold on the mean best value.
        threshold: f64,
    },
}

impl Claim {
    /// The claim's column name.
    pub fn name(&self) -> &str {
        match self {
            Claim::Best { name, .. } | Claim::Solved { name, .. } => name,
        }
    }
    /// The base it is about.
    pub fn base(&self) -> &str {
        match self {
            Claim::Best { base, .. } | Claim::Solved { base, .. } => base,
        }
    }
}

/// `[sweep]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// Output folder name under `results/` (default: the base's
    /// `experiment.name` plus `-sweep`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// How the axes combine; default `product`.
    #[serde(default)]
    pub mode: SweepMode,
    /// Base scenarios: a label and a path relative to this file. Empty: the
    /// file itself (without `[sweep]`) is the one base, labelled `self`.
    #[serde(default)]
    pub bases: BTreeMap<String, String>,
    /// Dotted key path -> list of values. A path may start with `LABEL:` to
    /// apply to one base only; `methods.SEL.FIELD` sets FIELD of every
    /// method whose `algorithm` or `name` is SEL.
    #[serde(default)]
    pub axes: toml::Table,
    /// Overrides applied to every reading (the `base` reading included),
    /// before the axes: a neighbourhood study around one reading fixes that
    /// reading here and varies one axis at a time. Dotted keys, as the axes.
    #[serde(default)]
    pub fixed: toml::Table,
    /// Explicit named readings: `name` plus dotted keys.
    #[serde(default)]
    pub cases: Vec<toml::Table>,
    /// Run the bases unchanged as a reading named `base` (first); default true.
    #[serde(default = "yes")]
    pub include_base: bool,
    /// The seed block: replaces every base's `experiment.seed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Runs per method: replaces every base's `experiment.runs`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runs: Option<usize>,
    /// Seeding of every reading; default `paired` (a sweep compares).
    #[serde(default = "paired")]
    pub seeding: Seeding,
    /// Keep only the methods with these `algorithm` names (all if empty).
    #[serde(default)]
    pub algorithms: Vec<String>,
    /// The method label whose paired differences against every other method
    /// are reported; default `NEPSO`.
    #[serde(default = "nepso")]
    pub reference: String,
    /// The paper's qualitative claims, one column each in `readings.csv`.
    #[serde(default)]
    pub claims: Vec<Claim>,
    /// Run each reading as a scenario folder of its own
    /// (`OUT/readings/<name>/`, checkpointed after every generation, with
    /// curves.csv), round by round, instead of in memory: for problems whose
    /// runs take minutes (the biped). One base only. Default false.
    #[serde(default)]
    pub folders: bool,
    /// Folder sweeps: run each job once. A method whose job in a reading is
    /// the job of an earlier reading (the same problem, seeds, method and
    /// the options its algorithm reads; an axis only NEPSO reads leaves the
    /// PSOs' jobs unchanged) is left out of the reading's folder, and the
    /// score takes its runs from the folder of the first reading that has
    /// it. Default false (every reading runs every method).
    #[serde(default, skip_serializing_if = "is_false")]
    pub share_jobs: bool,
    /// Folder sweeps: how the score table ranks readings; default
    /// `table11_shape` (the Table 11 confirmation's ranking).
    #[serde(default, skip_serializing_if = "RankBy::is_default")]
    pub rank_by: RankBy,
    /// Folder sweeps: the Tables 6–9 fit of every reading. The named sweep
    /// file (bases, seed block, runs) is run in memory with this sweep's
    /// readings as its cases (their `biped.` overrides left out), and its
    /// fit appears as `table69_fit` beside each reading's robot score.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table69: Option<String>,
    /// Folder sweeps: the adoption decision (docs/study-cpg.md, "Adoption
    /// on block D"). With it, the score is the adoption's tables instead of
    /// the screen's ([`super::adoption`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adoption: Option<AdoptionSpec>,
}

/// `[sweep.adoption]`: two candidate readings tested in a fixed sequence,
/// the context rows beside them, and the earlier blocks the power is
/// computed from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdoptionSpec {
    /// The candidate tested first (a reading of this sweep).
    pub first: String,
    /// The candidate tested only if the first passes; its Tables 6–9 fit
    /// decides whether it becomes the profile.
    pub second: String,
    /// The context rows' scenario (relative to the sweep file); its runs
    /// are in its `experiment.name` folder beside this sweep's.
    pub context: String,
    /// The folder, beside this sweep's, of `examples/python/pycma_biped.py`
    /// (`runs.csv`, `curves.csv`).
    pub pycma: String,
    /// The earlier block whose reading gives NEPSO's eq. 28 rate for T1's
    /// power and every method's final values for T2's.
    pub prior: PriorReading,
    /// More earlier blocks whose PSO eq. 28 counts are pooled with the
    /// prior's for T1's power.
    #[serde(default)]
    pub pooled: Vec<PriorReading>,
}

/// A reading of an earlier folder sweep (its file relative to this one).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorReading {
    /// The sweep file.
    pub sweep: String,
    /// The reading's name.
    pub reading: String,
}

/// How a folder sweep's score table ranks its readings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RankBy {
    /// The Table 11 screen's ranking: `shape`, then `baselines_under_eq27`, then `table11_fit`.
    #[default]
    Table11Shape,
    /// The NEPSO screen's ranking: `walk_shape`, then `shape`, then NEPSO's median walk
    /// distance (torso_x + S_max of its runs' final bests), then
    /// `table11_fit`.
    WalkShape,
}

impl RankBy {
    fn is_default(&self) -> bool {
        *self == RankBy::Table11Shape
    }
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn yes() -> bool {
    true
}

fn paired() -> Seeding {
    Seeding::Paired
}

fn nepso() -> String {
    "NEPSO".to_string()
}
