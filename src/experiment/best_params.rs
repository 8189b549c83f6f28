//! `best-params.csv`, the one owner of its format: per method of a biped
//! search, its best run's vector with named parameters, and (after `nepso
//! robustness`) three robustness columns after `branch`.
//!
//! ```text
//! method,run,fitness,branch[,robust_eq28_r<R>_n<N>,robust_walk_r<R>_n<N>,robust_median_fitness_r<R>_n<N>],<parameter names...>
//! ```
//!
//! Numbers are written as Rust prints them (the shortest text that reads
//! back to the same `f64`; the robustness median in its `{:?}` form), so
//! [`BestParams::read`] then [`BestParams::to_csv`] gives the file's bytes
//! back (a test does it on every committed file). `nepso run` and `nepso
//! merge` write it ([`super::outputs`]), `nepso robustness` adds the
//! columns ([`crate::study::robust_columns`]), `nepso evaluate` and the
//! reports read it.

use super::csv_text::field as csv_field;
use super::store::RunRecord;
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// The file's name in a results folder.
pub const FILE: &str = "best-params.csv";

/// The first columns, before the robustness columns and the parameters.
const HEAD: [&str; 4] = ["method", "run", "fitness", "branch"];

/// The robustness columns' name prefixes, in their order.
pub const ROBUST_PREFIXES: [&str; 3] = ["robust_eq28_", "robust_walk_", "robust_median_fitness_"];

/// One row: a method's best run.
#[derive(Debug, Clone, PartialEq)]
pub struct BestRow {
    /// The method's label.
    pub method: String,
    /// The run the vector comes from.
    pub run: usize,
    /// Its fitness.
    pub fitness: f64,
    /// Its fitness branch (`eq27`, `eq28`, `failed:...`).
    pub branch: String,
    /// The robustness columns: eq. 28 fraction, walk fraction, median
    /// fitness of the perturbed copies.
    pub robust: Option<[f64; 3]>,
    /// The vector, in [`BestParams::names`] order.
    pub params: Vec<f64>,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq)]
pub struct BestParams {
    /// The parameter names, in column order.
    pub names: Vec<String>,
    /// The robustness columns' names, when the file has them.
    pub robust_names: Option<[String; 3]>,
    /// One row per method, in scenario order.
    pub rows: Vec<BestRow>,
}

impl BestParams {
    /// The file of a search: each method's best run (`None` for a method
    /// without one is left out), the parameters named `names`.
    pub fn from_records(names: &[String], best: &[Option<&RunRecord>]) -> Self {
        let rows = best
            .iter()
            .flatten()
            .filter_map(|r| {
                let b = r.best.as_ref()?;
                Some(BestRow {
                    method: r.method.clone(),
                    run: r.run,
                    fitness: b.evaluation.value,
                    branch: b.evaluation.tag.clone().unwrap_or_default(),
                    robust: None,
                    params: b.position.clone(),
                })
            })
            .collect();
        BestParams {
            names: names.to_vec(),
            robust_names: None,
            rows,
        }
    }

    /// The file's text.
    pub fn to_csv(&self) -> String {
        let mut s = HEAD.join(",");
        for n in self.robust_names.iter().flatten() {
            s.push(',');
            s.push_str(&csv_field(n));
        }
        for n in &self.names {
            s.push(',');
            s.push_str(&csv_field(n));
        }
        s.push('\n');
        for r in &self.rows {
            let _ = write!(
                s,
                "{},{},{},{}",
                csv_field(&r.method),
                r.run,
                r.fitness,
                csv_field(&r.branch)
            );
            if self.robust_names.is_some() {
                let [e, w, m] = r.robust.unwrap_or([f64::NAN; 3]);
                let _ = write!(s, ",{e},{w},{m:?}");
            }
            for x in &r.params {
                let _ = write!(s, ",{x}");
            }
            s.push('\n');
        }
        s
    }

    /// Parse `text`, the content of `path` (for the messages).
    pub fn parse(path: &Path, text: &str) -> Result<Self> {
        let mut rd = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(text.as_bytes());
        let header: Vec<String> = rd
            .headers()
            .with_context(|| format!("{}: reading the header", path.display()))?
            .iter()
            .map(String::from)
            .collect();
        if header.len() < HEAD.len() || header[..HEAD.len()] != HEAD {
            bail!(
                "{}: not a best-params.csv: its header must start with `{}` (it starts with `{}`)",
                path.display(),
                HEAD.join(","),
                header.iter().take(4).cloned().collect::<Vec<_>>().join(",")
            );
        }
        let rest = &header[HEAD.len()..];
        let robust = rest.len() >= 3
            && rest
                .iter()
                .zip(ROBUST_PREFIXES)
                .all(|(h, p)| h.starts_with(p));
        let robust_names = robust.then(|| [rest[0].clone(), rest[1].clone(), rest[2].clone()]);
        let names: Vec<String> = rest[if robust { 3 } else { 0 }..].to_vec();
        if let Some(n) = names.iter().find(|n| n.starts_with("robust_")) {
            bail!(
                "{}: column `{n}` is a robustness column out of place (they follow `branch`)",
                path.display()
            );
        }
        let mut rows = Vec::new();
        for (i, rec) in rd.records().enumerate() {
            let line = i + 2;
            let rec = rec.with_context(|| format!("{}: line {line}", path.display()))?;
            if rec.len() != header.len() {
                bail!(
                    "{}: line {line} has {} cells, the header {}",
                    path.display(),
                    rec.len(),
                    header.len()
                );
            }
            let num = |k: usize| -> Result<f64> {
                rec[k].parse::<f64>().with_context(|| {
                    format!(
                        "{}: line {line}, column `{}`: `{}` is not a number",
                        path.display(),
                        header[k],
                        &rec[k]
                    )
                })
            };
            let run = rec[1].parse::<usize>().with_context(|| {
                format!(
                    "{}: line {line}, column `run`: `{}` is not a run index",
                    path.display(),
                    &rec[1]
                )
            })?;
            let first = HEAD.len() + if robust { 3 } else { 0 };
            rows.push(BestRow {
                method: rec[0].to_string(),
                run,
                fitness: num(2)?,
                branch: rec[3].to_string(),
                robust: if robust {
                    Some([num(4)?, num(5)?, num(6)?])
                } else {
                    None
                },
                params: (first..header.len()).map(num).collect::<Result<_>>()?,
            });
        }
        Ok(BestParams {
            names,
            robust_names,
            rows,
        })
    }

    /// Read the file at `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        Self::parse(path, &text)
    }

    /// The row of method `method`.
    pub fn row(&self, method: &str) -> Option<&BestRow> {
        self.rows.iter().find(|r| r.method == method)
    }

    /// The same file without its robustness columns.
    pub fn without_robustness(&self) -> Self {
        let mut b = self.clone();
        b.robust_names = None;
        for r in &mut b.rows {
            r.robust = None;
        }
        b
    }
}

/// Whether the `best-params.csv` at `path` holds robustness columns over
/// exactly the rows of `fresh` (the text of one without them). A resumed
/// `nepso run` then keeps the file: the columns are a function of those
/// rows and the scenario seed, and rewriting it would lose them.
pub fn holds_robustness_of(path: &Path, fresh: &str) -> bool {
    let (Ok(old), Ok(fresh)) = (BestParams::read(path), BestParams::parse(path, fresh)) else {
        return false;
    };
    old.robust_names.is_some() && old.without_robustness() == fresh
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLAIN: &str = "method,run,fitness,branch,a,b\n\
                         \"PSO, one\",3,25.5,eq28,0.1,-0.0000002\nNEPSO,0,-100,failed:crashed,1,0\n";

    #[test]
    fn a_file_reads_back_to_its_bytes_with_and_without_robustness() {
        let p = Path::new("best-params.csv");
        let b = BestParams::parse(p, PLAIN).unwrap();
        assert_eq!(b.names, ["a", "b"]);
        assert_eq!(b.rows[0].method, "PSO, one");
        assert_eq!(b.rows[0].params, [0.1, -2e-7]);
        assert_eq!(b.to_csv(), PLAIN);
        let robust = "method,run,fitness,branch,robust_eq28_r0.01_n20,robust_walk_r0.01_n20,\
                      robust_median_fitness_r0.01_n20,a,b\nNEPSO,0,25.5,eq28,0.95,0.1,25.0,1,2\n";
        let r = BestParams::parse(p, robust).unwrap();
        assert_eq!(r.rows[0].robust, Some([0.95, 0.1, 25.0]));
        assert_eq!(r.to_csv(), robust);
        assert_eq!(r.without_robustness().robust_names, None);
    }

    #[test]
    fn damaged_files_are_named_with_their_line_and_column() {
        let p = Path::new("x/best-params.csv");
        let e = BestParams::parse(p, "method,run,value\n").unwrap_err();
        assert!(e.to_string().contains("not a best-params.csv"), "{e}");
        let e = BestParams::parse(p, "method,run,fitness,branch,a\nN,0,1,eq27,zz\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x/best-params.csv: line 2, column `a`: `zz` is not a number"
        );
        let e = BestParams::parse(p, "method,run,fitness,branch,a\nN,-1,1,eq27,2\n").unwrap_err();
        assert!(e.to_string().contains("`-1` is not a run index"), "{e}");
        let e = BestParams::parse(p, "method,run,fitness,branch,a\nN,0,1\n").unwrap_err();
        assert!(format!("{e:#}").contains("line 2"), "{e:#}");
    }

    #[test]
    fn robustness_is_kept_only_over_the_same_rows() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(FILE);
        let mut b = BestParams::parse(&path, PLAIN).unwrap();
        assert!(!holds_robustness_of(&path, PLAIN), "no file yet");
        b.robust_names = Some([
            "robust_eq28_x".into(),
            "robust_walk_x".into(),
            "robust_median_fitness_x".into(),
        ]);
        for r in &mut b.rows {
            r.robust = Some([1.0, 0.5, 20.0]);
        }
        std::fs::write(&path, b.to_csv()).unwrap();
        assert!(holds_robustness_of(&path, PLAIN));
        let other = PLAIN.replace("25.5", "25.6");
        assert!(!holds_robustness_of(&path, &other));
        std::fs::write(&path, PLAIN).unwrap();
        assert!(!holds_robustness_of(&path, PLAIN), "no columns to keep");
    }
}
