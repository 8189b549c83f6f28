//! Parameter files, the input of `nepso evaluate`: one CPG parameter
//! vector by name, as TOML (a `[params]` table of named values and
//! optionally a `[biped]` table) or CSV (a header of names and one row of
//! values, or `name,value` rows); or one method's row of a search's
//! `best-params.csv` (read by its owner, [`super::best_params`]). Also a
//! biped configuration file (a `[biped]` table, or the bare fields).

use super::best_params::{self, BestParams};
use crate::biped::BipedConfig;
use crate::cpg::ParamSpace;
use anyhow::Context;
use std::path::Path;

/// Parse a biped configuration: a `[biped]` table or the bare fields.
pub fn parse_config(text: &str) -> anyhow::Result<BipedConfig> {
    let v: toml::Table = toml::from_str(text)?;
    let t = match v.get("biped") {
        Some(toml::Value::Table(t)) => t.clone(),
        Some(_) => anyhow::bail!("`biped` must be a table"),
        None => v,
    };
    Ok(toml::Value::Table(t).try_into()?)
}

/// A parameter file's content.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamFile {
    /// The named values, in file order.
    pub named: Vec<(String, f64)>,
    /// The `[biped]` table, if the file has one.
    pub config: Option<BipedConfig>,
}

/// Read a parameter file (TOML `[params]` + optional `[biped]`, or CSV).
pub fn read_params(path: &Path) -> anyhow::Result<ParamFile> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let is_csv = path.extension().and_then(|e| e.to_str()) == Some("csv");
    if is_csv {
        let mut rd = csv::ReaderBuilder::new()
            .has_headers(false)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let recs: Vec<csv::StringRecord> = rd.records().collect::<Result<_, _>>()?;
        let mut out = Vec::new();
        let two_col = recs.iter().all(|r| r.len() == 2) && recs.len() > 2;
        if two_col {
            for r in &recs {
                if r[0].eq_ignore_ascii_case("name") {
                    continue;
                }
                out.push((
                    r[0].to_string(),
                    r[1].parse::<f64>()
                        .with_context(|| format!("value of `{}`", &r[0]))?,
                ));
            }
        } else {
            anyhow::ensure!(
                recs.len() >= 2,
                "a CSV needs a header row of names and a row of values"
            );
            for (n, v) in recs[0].iter().zip(recs[1].iter()) {
                out.push((
                    n.to_string(),
                    v.parse::<f64>()
                        .with_context(|| format!("value of `{n}`"))?,
                ));
            }
        }
        return Ok(ParamFile {
            named: out,
            config: None,
        });
    }
    let v: toml::Table =
        toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    for k in v.keys() {
        anyhow::ensure!(
            k == "params" || k == "biped",
            "unknown top-level key `{k}` (expected `params` and optionally `biped`)"
        );
    }
    let cfg = match v.get("biped") {
        Some(b) => Some(
            b.clone()
                .try_into::<BipedConfig>()
                .context("the [biped] table")?,
        ),
        None => None,
    };
    let params = v
        .get("params")
        .and_then(|p| p.as_table())
        .context("no [params] table")?;
    let mut out = Vec::new();
    for (k, val) in params {
        let x = val
            .as_float()
            .or_else(|| val.as_integer().map(|i| i as f64))
            .with_context(|| format!("parameter `{k}` is not a number"))?;
        out.push((k.clone(), x));
    }
    Ok(ParamFile {
        named: out,
        config: cfg,
    })
}

/// [`ParamSpace::vector_from_named`] as an `anyhow` error (the CLI's).
pub fn to_vector(space: &ParamSpace, named: &[(String, f64)]) -> anyhow::Result<Vec<f64>> {
    space.vector_from_named(named).map_err(anyhow::Error::msg)
}

/// Whether the file at `path` is a search's `best-params.csv` (its
/// header starts with the format's columns).
pub fn is_best_params(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| {
            t.lines()
                .next()
                .map(|l| l.starts_with("method,run,fitness,branch"))
        })
        .unwrap_or(false)
}

/// The vector of method `method` in the `best-params.csv` at `path` (the
/// file's one row when `method` is `None` and it has one), as a parameter
/// file; the robot is the search's (`scenario.toml` beside it).
pub fn read_best_params(path: &Path, method: Option<&str>) -> anyhow::Result<ParamFile> {
    let file = BestParams::read(path)?;
    let methods: Vec<&str> = file.rows.iter().map(|r| r.method.as_str()).collect();
    let row = match method {
        Some(m) => file
            .row(m)
            .with_context(|| format!("{}: no method `{m}`; it has {methods:?}", path.display()))?,
        None if file.rows.len() == 1 => &file.rows[0],
        None => anyhow::bail!(
            "{} holds the best vectors of {} methods {methods:?}: name one with --method",
            path.display(),
            file.rows.len()
        ),
    };
    let scenario = path.with_file_name("scenario.toml");
    let config = if scenario.is_file() {
        let loaded = super::LoadedScenario::load(&scenario)?;
        Some(loaded.scenario.biped.clone().unwrap_or_default())
    } else {
        None
    };
    Ok(ParamFile {
        named: file
            .names
            .iter()
            .cloned()
            .zip(row.params.iter().copied())
            .collect(),
        config,
    })
}

/// [`read_params`], or with a `best-params.csv` [`read_best_params`].
pub fn read_any(path: &Path, method: Option<&str>) -> anyhow::Result<ParamFile> {
    if is_best_params(path) {
        read_best_params(path, method)
    } else {
        anyhow::ensure!(
            method.is_none(),
            "--method picks a row of a search's {}; {} is a parameter file",
            best_params::FILE,
            path.display()
        );
        read_params(path)
    }
}
