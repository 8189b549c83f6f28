//! Reading one results folder: `summary.csv` and `scenario.toml`.

use crate::experiment::best_params::{self, BestParams};
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

pub(crate) use crate::experiment::csv_text::CsvTable;

impl CsvTable {
    /// The rows whose column `col` is `value`.
    pub(crate) fn rows_where(&self, col: &str, value: &str) -> Result<Vec<&Vec<String>>> {
        let c = self.col(col)?;
        Ok(self.rows.iter().filter(|r| r[c] == value).collect())
    }

    /// Cell `col` of `row`, parsed as a number (`None` when empty or not a
    /// number).
    pub(crate) fn num(&self, row: &[String], col: &str) -> Option<f64> {
        let c = self.col(col).ok()?;
        row.get(c)?.trim().parse().ok()
    }

    /// Cell `col` of `row`, as text (empty when the column is missing).
    pub(crate) fn text<'a>(&self, row: &'a [String], col: &str) -> &'a str {
        self.col(col)
            .ok()
            .and_then(|c| row.get(c))
            .map_or("", |s| s.as_str())
    }
}

/// One row of `summary.csv`: the very type the runner writes it from
/// (`paper_value` and `paper_time_us` are optional columns; empty cells are
/// `None`).
pub type MethodRow = crate::experiment::SummaryRow;

impl MethodRow {
    /// Context rows (CMA-ES, random search) are labelled "(not in paper)"
    /// by the scenarios; they are shown but not ranked with the paper's five.
    pub fn is_context(&self) -> bool {
        self.method.contains("not in paper")
    }
}

/// What a results folder holds, as the report needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct FolderResult {
    /// The folder as given on the command line.
    pub dir: PathBuf,
    /// `experiment.name` of its scenario (the folder name if absent).
    pub name: String,
    /// `experiment.description`, if any.
    pub description: Option<String>,
    /// `problem.function` (e.g. `sphere`), if a test function.
    pub function: Option<String>,
    /// `problem.dimension`.
    pub dimension: Option<usize>,
    /// Larger is better (the biped's fitness, `problem.kind = "biped"`);
    /// the test functions are minimised.
    pub maximise: bool,
    /// The `[interpretation]` fields the scenario sets, `key = value` in
    /// key order (empty: the documented defaults).
    pub interpretation: Vec<(String, String)>,
    /// Overrides of `[[methods]]` parameters that differ between folders
    /// are not parsed; the rows are the methods in `summary.csv` order.
    pub rows: Vec<MethodRow>,
    /// From `best-params.csv` (biped searches, after `nepso robustness`):
    /// per method, the robustness header and the cells of its best gait
    /// (`robust_eq28_*`, `robust_walk_*` columns), e.g. `eq28 0.95, walk 0.6`.
    pub robust: Option<RobustCells>,
}

/// The robustness header of a folder and, per method, its cell.
pub(crate) type RobustCells = (String, Vec<(String, String)>);

fn render_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The robustness cells of a `best-params.csv`, if it has them.
fn load_robust(path: &Path) -> Result<Option<RobustCells>> {
    let file = BestParams::read(path)?;
    let Some(names) = &file.robust_names else {
        return Ok(None);
    };
    let tail = names[0]
        .trim_start_matches(best_params::ROBUST_PREFIXES[0])
        .replace('_', ", ");
    let cells = file
        .rows
        .iter()
        .map(|r| {
            let txt = match r.robust {
                Some([e, w, _]) => format!("eq28 {e:.2}, walk {w:.2}"),
                _ => "–".to_string(),
            };
            (r.method.clone(), txt)
        })
        .collect();
    Ok(Some((format!("best gait robust ({tail})"), cells)))
}

/// Read `dir/summary.csv` and (if present) `dir/scenario.toml`.
pub fn load_folder(dir: &Path) -> Result<FolderResult> {
    let summary = dir.join("summary.csv");
    let text = std::fs::read_to_string(&summary)
        .with_context(|| format!("reading {}", summary.display()))?;
    let rows = crate::experiment::summary::parse(&summary, &text)?;
    let mut out = FolderResult {
        dir: dir.to_path_buf(),
        name: dir
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| dir.display().to_string()),
        description: None,
        function: None,
        dimension: None,
        maximise: false,
        interpretation: Vec::new(),
        rows,
        robust: None,
    };
    let best = dir.join(best_params::FILE);
    if best.is_file() {
        out.robust = load_robust(&best)?;
    }
    let scen = dir.join("scenario.toml");
    if scen.is_file() {
        let text = std::fs::read_to_string(&scen)
            .with_context(|| format!("reading {}", scen.display()))?;
        // Generic parse: the report needs four fields and must not break
        // when the scenario format grows.
        let v: toml::Table = text
            .parse()
            .with_context(|| format!("{}: not valid TOML", scen.display()))?;
        let get = |t: &str, k: &str| v.get(t).and_then(|t| t.get(k)).cloned();
        if let Some(toml::Value::String(n)) = get("experiment", "name") {
            out.name = n;
        }
        if let Some(toml::Value::String(d)) = get("experiment", "description") {
            out.description = Some(d);
        }
        if let Some(toml::Value::String(f)) = get("problem", "function") {
            out.function = Some(f);
        }
        if let Some(toml::Value::String(k)) = get("problem", "kind") {
            out.maximise = k == "biped";
        }
        if let Some(toml::Value::Integer(d)) = get("problem", "dimension") {
            out.dimension = usize::try_from(d).ok();
        }
        if let Some(toml::Value::Table(t)) = v.get("interpretation") {
            out.interpretation = t
                .iter()
                .map(|(k, v)| (k.clone(), render_value(v)))
                .collect();
        }
        // The biped's search-box reading is an interpretation too: show it,
        // so a tau1-range variant is not labelled "defaults".
        if let Some(r) = get("biped", "tau1_range") {
            out.interpretation
                .push(("biped.tau1_range".to_string(), render_value(&r)));
        }
        // The robot readings and the robust objective too.
        let biped = v.get("biped");
        for (table, keys) in [
            ("robust", &["episodes", "rel", "aggregate", "quantile"][..]),
            ("fitness", &["eq28_min_forward", "eq28_min_step"][..]),
        ] {
            for k in keys {
                if let Some(x) = biped.and_then(|b| b.get(table)).and_then(|t| t.get(k)) {
                    out.interpretation
                        .push((format!("biped.{table}.{k}"), render_value(x)));
                }
            }
        }
        // Every field of the robot, control and CPG tables is a reading
        // (the Table 10 scenarios set none of them), and so is every
        // simulation field but the paper's T_pre and y_stable: the paper-fit
        // robot is `biped.model.inertia_radius=0.005`, not "defaults".
        for table in ["model", "control", "cpg", "sim"] {
            let Some(toml::Value::Table(t)) = biped.and_then(|b| b.get(table)) else {
                continue;
            };
            for (k, x) in t {
                if table == "sim" && (k == "t_pre" || k == "y_stable") {
                    continue;
                }
                out.interpretation
                    .push((format!("biped.{table}.{k}"), render_value(x)));
            }
        }
    }
    Ok(out)
}
