//! From a sweep file to its readings: the axes combined (product or one at
//! a time), the explicit cases, and each reading applied to each base
//! scenario as overrides of its TOML, then parsed and validated like any
//! scenario (so a bad value is the usual clear error, named by reading).

use super::spec::{SweepMode, SweepSection};
use crate::experiment::scenario::{LoadedScenario, ScenarioError};
use std::path::{Path, PathBuf};

/// The most readings one sweep may expand into (a typo in an axis should
/// not silently ask for a billion runs).
pub const MAX_READINGS: usize = 200_000;

/// A loaded sweep: its `[sweep]` table and its base scenarios.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub path: PathBuf,
    /// Its `[sweep]` table.
    pub spec: SweepSection,
    /// The base scenarios, in label order (`self` for an inline sweep).
    pub bases: Vec<Base>,
}

/// One base scenario of a sweep.
#[derive(Debug, Clone)]
pub struct Base {
    /// Its label (`[sweep.bases]` key, or `self`).
    pub label: String,
    /// Where it was read from.
    pub path: PathBuf,
    /// Its content, as TOML, with the sweep's seed block applied.
    pub table: toml::Table,
}

/// One reading: a name and the overrides that make it.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingSpec {
    /// Readable name, e.g. `velocity_clamp=none+update=asynchronous`.
    pub name: String,
    /// (dotted key path, value) overrides, in axis order.
    pub overrides: Vec<(String, toml::Value)>,
}

impl ReadingSpec {
    /// The overrides as (key path, value as TOML text; strings unquoted).
    pub fn fields(&self) -> Vec<(String, String)> {
        self.overrides
            .iter()
            .map(|(k, v)| (k.clone(), value_text(v)))
            .collect()
    }
}

/// A reading applied to one base: what [`expand_file`] returns.
#[derive(Debug, Clone)]
pub struct Reading {
    /// The reading's name.
    pub name: String,
    /// The base's label.
    pub base: String,
    /// (key path, value text) of the overrides.
    pub fields: Vec<(String, String)>,
    /// The base with the overrides, parsed and validated.
    pub loaded: LoadedScenario,
}

/// Whether the file at `p` is a sweep file (it has a top-level `[sweep]`
/// table); `false` if it cannot be read or parsed.
pub fn is_sweep_file(p: &Path) -> bool {
    std::fs::read_to_string(p)
        .ok()
        .and_then(|t| toml::from_str::<toml::Table>(&t).ok())
        .is_some_and(|t| t.contains_key("sweep"))
}

/// Every reading of the sweep file at `path`, applied to every base.
pub fn expand_file(path: &Path) -> Result<Vec<Reading>, ScenarioError> {
    let sweep = Sweep::load(path)?;
    let mut out = Vec::new();
    for r in sweep.readings()? {
        for b in 0..sweep.bases.len() {
            out.push(Reading {
                name: r.name.clone(),
                base: sweep.bases[b].label.clone(),
                fields: r.fields(),
                loaded: sweep.instantiate(&r, b)?,
            });
        }
    }
    Ok(out)
}

fn error(file: &Path, field: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError {
        file: file.to_path_buf(),
        field: field.to_string(),
        line: None,
        message: message.into(),
    }
}

/// A value as a reading name or CSV cell shows it (strings unquoted).
pub fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The short form of a key path in a reading name.
fn short_key(path: &str) -> String {
    let (label, rest) = match path.split_once(':') {
        Some((l, r)) => (Some(l), r),
        None => (None, path),
    };
    let rest = rest
        .strip_prefix("interpretation.")
        .or_else(|| rest.strip_prefix("methods."))
        .or_else(|| rest.strip_prefix("biped."))
        .or_else(|| rest.strip_prefix("problem."))
        .unwrap_or(rest);
    match label {
        Some(l) => format!("{l}:{rest}"),
        None => rest.to_string(),
    }
}

impl Sweep {
    /// Read a sweep file: a `[sweep]` table plus either `[sweep.bases]` or
    /// the tables of a scenario (an inline sweep of that scenario).
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::load_with(path, None, None)
    }

    /// [`Sweep::load`] with the seed block replaced (`nepso sweep --seed
    /// --runs`, the confirmation on a fresh block).
    pub fn load_with(
        path: &Path,
        seed: Option<u64>,
        runs: Option<usize>,
    ) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| error(path, "", format!("cannot read the file: {e}")))?;
        Self::from_text_with(path, &text, seed, runs)
    }

    /// Parse a sweep from `text`, reporting errors against `path`.
    pub fn from_text(path: &Path, text: &str) -> Result<Self, ScenarioError> {
        Self::from_text_with(path, text, None, None)
    }

    fn from_text_with(
        path: &Path,
        text: &str,
        seed: Option<u64>,
        runs: Option<usize>,
    ) -> Result<Self, ScenarioError> {
        let mut table: toml::Table =
            toml::from_str(text).map_err(|e| error(path, "", e.message().trim().to_string()))?;
        let raw = table.remove("sweep").ok_or_else(|| {
            error(
                path,
                "sweep",
                "missing: a sweep file needs a [sweep] table (a plain scenario runs with `nepso run`)",
            )
        })?;
        let mut spec: SweepSection = raw
            .try_into()
            .map_err(|e: toml::de::Error| error(path, "sweep", e.message().trim().to_string()))?;
        if seed.is_some() {
            spec.seed = seed;
        }
        if let Some(r) = runs {
            if r == 0 {
                return Err(error(path, "sweep.runs", "must be at least 1"));
            }
            spec.runs = Some(r);
        }
        let mut bases = Vec::new();
        if spec.bases.is_empty() {
            bases.push(Base {
                label: "self".into(),
                path: path.to_path_buf(),
                table,
            });
        } else {
            if let Some(k) = table.keys().next() {
                return Err(error(
                    path,
                    k,
                    "a sweep with [sweep.bases] takes its scenarios from those files; remove this table",
                ));
            }
            let dir = path.parent().unwrap_or(Path::new("."));
            for (label, rel) in &spec.bases {
                if label.is_empty() || label == "self" || label.contains([':', '.']) {
                    return Err(error(
                        path,
                        &format!("sweep.bases.{label}"),
                        "a base label must be non-empty, not `self`, without `:` or `.`",
                    ));
                }
                let p = dir.join(rel);
                let t = std::fs::read_to_string(&p).map_err(|e| {
                    error(
                        path,
                        &format!("sweep.bases.{label}"),
                        format!("cannot read {}: {e}", p.display()),
                    )
                })?;
                // Parsed as a scenario first, so a broken base is reported
                // against its own file and line.
                LoadedScenario::from_text(&p, t.clone())?;
                let table: toml::Table =
                    toml::from_str(&t).map_err(|e| error(&p, "", e.to_string()))?;
                bases.push(Base {
                    label: label.clone(),
                    path: p,
                    table,
                });
            }
        }
        let sweep = Sweep {
            path: path.to_path_buf(),
            spec,
            bases,
        };
        sweep.apply_block()
    }

    /// The sweep's seed block, seeding and method filter, written into every
    /// base.
    fn apply_block(mut self) -> Result<Self, ScenarioError> {
        let spec = self.spec.clone();
        for b in &mut self.bases {
            let exp = b
                .table
                .entry("experiment")
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            let exp = exp
                .as_table_mut()
                .ok_or_else(|| error(&b.path, "experiment", "must be a table"))?;
            if let Some(seed) = spec.seed {
                let seed = i64::try_from(seed)
                    .map_err(|_| error(&self.path, "sweep.seed", "must be at most 2^63 - 1"))?;
                exp.insert("seed".into(), toml::Value::Integer(seed));
            }
            if let Some(runs) = spec.runs {
                exp.insert("runs".into(), toml::Value::Integer(runs as i64));
            }
            let seeding = toml::Value::try_from(spec.seeding).expect("an enum serialises");
            exp.insert("seeding".into(), seeding);
            if !spec.algorithms.is_empty() {
                let Some(toml::Value::Array(ms)) = b.table.get_mut("methods") else {
                    return Err(error(&b.path, "methods", "missing [[methods]]"));
                };
                ms.retain(|m| {
                    m.get("algorithm")
                        .and_then(|a| a.as_str())
                        .is_some_and(|a| spec.algorithms.iter().any(|k| k == a))
                });
                let kept: Vec<String> = ms
                    .iter()
                    .filter_map(|m| m.get("name").and_then(|n| n.as_str()).map(String::from))
                    .collect();
                if kept.is_empty() {
                    return Err(error(
                        &self.path,
                        "sweep.algorithms",
                        format!("no method of base `{}` is kept", b.label),
                    ));
                }
                // The paper's values of methods that were left out go too.
                if let Some(vals) = b
                    .table
                    .get_mut("paper")
                    .and_then(|p| p.get_mut("values"))
                    .and_then(|v| v.as_table_mut())
                {
                    vals.retain(|k, _| kept.iter().any(|n| n == k));
                }
            }
        }
        for c in &self.spec.claims {
            if !self.bases.iter().any(|b| b.label == c.base()) {
                return Err(error(
                    &self.path,
                    &format!("sweep.claims.{}", c.name()),
                    format!("no base is labelled `{}`", c.base()),
                ));
            }
        }
        Ok(self)
    }

    /// The readings, in order: `base` (if included), the axes (product or
    /// one at a time), then the cases.
    pub fn readings(&self) -> Result<Vec<ReadingSpec>, ScenarioError> {
        let mut axes: Vec<(String, Vec<toml::Value>)> = Vec::new();
        for (key, values) in &self.spec.axes {
            let field = format!("sweep.axes.{key}");
            let list = match values {
                toml::Value::Array(a) if !a.is_empty() => a.clone(),
                _ => {
                    return Err(error(
                        &self.path,
                        &field,
                        "must be a non-empty list of values, e.g. [0.2, 0.5, \"none\"]",
                    ))
                }
            };
            self.check_label(key, &field)?;
            axes.push((key.clone(), list));
        }
        for key in self.spec.fixed.keys() {
            self.check_label(key, &format!("sweep.fixed.{key}"))?;
        }
        let mut out = Vec::new();
        if self.spec.include_base {
            out.push(ReadingSpec {
                name: "base".into(),
                overrides: Vec::new(),
            });
        }
        match self.spec.mode {
            SweepMode::Product if !axes.is_empty() => {
                let total = axes
                    .iter()
                    .try_fold(1usize, |acc, (_, v)| acc.checked_mul(v.len()))
                    .filter(|&n| n <= MAX_READINGS)
                    .ok_or_else(|| {
                        error(
                            &self.path,
                            "sweep.axes",
                            format!("the product has more than {MAX_READINGS} readings; use fewer values or mode = \"one_at_a_time\""),
                        )
                    })?;
                for mut k in 0..total {
                    // Odometer order: the last axis varies fastest.
                    let mut idx = vec![0; axes.len()];
                    for a in (0..axes.len()).rev() {
                        idx[a] = k % axes[a].1.len();
                        k /= axes[a].1.len();
                    }
                    let overrides: Vec<(String, toml::Value)> = axes
                        .iter()
                        .zip(&idx)
                        .map(|((key, vals), &i)| (key.clone(), vals[i].clone()))
                        .collect();
                    out.push(named(overrides));
                }
            }
            SweepMode::Product => {}
            SweepMode::OneAtATime => {
                for (key, vals) in &axes {
                    for v in vals {
                        out.push(named(vec![(key.clone(), v.clone())]));
                    }
                }
            }
        }
        for (i, case) in self.spec.cases.iter().enumerate() {
            out.push(self.case(i, case)?);
        }
        if out.len() > MAX_READINGS {
            return Err(error(
                &self.path,
                "sweep",
                format!("more than {MAX_READINGS} readings"),
            ));
        }
        for (i, r) in out.iter().enumerate() {
            if out[..i].iter().any(|o| o.name == r.name) {
                return Err(error(
                    &self.path,
                    "sweep",
                    format!("two readings are named `{}`; names must be unique", r.name),
                ));
            }
        }
        Ok(out)
    }

    /// The folder a sweep writes to unless told otherwise:
    /// `results/<sweep.name>` (`results/sweep` without a name).
    pub fn default_out(&self) -> PathBuf {
        Path::new(crate::experiment::scenario::RESULTS)
            .join(self.spec.name.as_deref().unwrap_or("sweep"))
    }

    /// Build every reading on every base (what `nepso check` does with a
    /// sweep file), and describe the sweep in one line.
    pub fn check(&self) -> Result<String, ScenarioError> {
        let readings = self.readings()?;
        for r in &readings {
            for b in 0..self.bases.len() {
                crate::experiment::Experiment::build(self.instantiate(r, b)?)?;
            }
        }
        Ok(format!(
            "sweep: {} readings x {} base(s) [{}]",
            readings.len(),
            self.bases.len(),
            self.bases
                .iter()
                .map(|b| b.label.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    }

    /// Every name in `names` is a reading of this sweep (`--reading`).
    pub fn check_names(&self, names: &[String]) -> Result<(), ScenarioError> {
        let readings = self.readings()?;
        match names
            .iter()
            .find(|n| !readings.iter().any(|r| &r.name == *n))
        {
            Some(name) => Err(error(
                &self.path,
                "sweep",
                format!("no reading of this sweep is named `{name}`"),
            )),
            None => Ok(()),
        }
    }

    /// Case `i` of `[[sweep.cases]]` as a reading.
    fn case(&self, i: usize, case: &toml::Table) -> Result<ReadingSpec, ScenarioError> {
        let field = format!("sweep.cases[{i}]");
        let name = match case.get("name") {
            Some(toml::Value::String(s)) if !s.trim().is_empty() => s.clone(),
            _ => {
                return Err(error(
                    &self.path,
                    &format!("{field}.name"),
                    "every case needs a non-empty `name`",
                ))
            }
        };
        let mut overrides = Vec::new();
        for (k, v) in case.iter().filter(|(k, _)| *k != "name") {
            self.check_label(k, &format!("{field}.{k}"))?;
            overrides.push((k.clone(), v.clone()));
        }
        Ok(ReadingSpec { name, overrides })
    }

    /// A `LABEL:` prefix must name a base.
    fn check_label(&self, key: &str, field: &str) -> Result<(), ScenarioError> {
        if let Some((label, _)) = key.split_once(':') {
            if !self.bases.iter().any(|b| b.label == label) {
                let labels: Vec<&str> = self.bases.iter().map(|b| b.label.as_str()).collect();
                return Err(error(
                    &self.path,
                    field,
                    format!("no base is labelled `{label}`; allowed: {labels:?}"),
                ));
            }
        }
        Ok(())
    }

    /// Reading `r` applied to base `b`, parsed and validated.
    pub fn instantiate(&self, r: &ReadingSpec, b: usize) -> Result<LoadedScenario, ScenarioError> {
        let base = &self.bases[b];
        let mut table = base.table.clone();
        for (key, value) in self
            .spec
            .fixed
            .iter()
            .chain(r.overrides.iter().map(|(k, v)| (k, v)))
        {
            let path = match key.split_once(':') {
                Some((label, rest)) if label == base.label => rest,
                Some(_) => continue,
                None => key.as_str(),
            };
            set_path(&mut table, path, value.clone()).map_err(|m| {
                error(
                    &self.path,
                    key,
                    format!("reading `{}`, base `{}`: {m}", r.name, base.label),
                )
            })?;
        }
        let text = toml::to_string(&table).map_err(|e| error(&base.path, "", e.to_string()))?;
        LoadedScenario::from_text(&base.path, text).map_err(|e| ScenarioError {
            file: self.path.clone(),
            field: e.field.clone(),
            line: None,
            message: format!(
                "reading `{}` on base `{}` ({}): {}",
                r.name,
                base.label,
                base.path.display(),
                e.message
            ),
        })
    }
}

fn named(overrides: Vec<(String, toml::Value)>) -> ReadingSpec {
    let name = overrides
        .iter()
        .map(|(k, v)| format!("{}={}", short_key(k), value_text(v)))
        .collect::<Vec<_>>()
        .join("+");
    ReadingSpec { name, overrides }
}

/// Set `path` (dotted) in `table` to `value`, creating tables on the way.
/// `methods.SEL.FIELD` sets FIELD in every `[[methods]]` table whose
/// `algorithm` or `name` is SEL.
pub(crate) fn set_path(
    table: &mut toml::Table,
    path: &str,
    value: toml::Value,
) -> Result<(), String> {
    let segs: Vec<&str> = path.split('.').collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(format!("`{path}` is not a dotted key path"));
    }
    if segs[0] == "methods" {
        if segs.len() != 3 {
            return Err(format!(
                "`{path}`: a method field is `methods.<algorithm or name>.<field>`"
            ));
        }
        let Some(toml::Value::Array(ms)) = table.get_mut("methods") else {
            return Err("the base has no [[methods]]".into());
        };
        let mut hit = 0;
        for m in ms.iter_mut().filter_map(|m| m.as_table_mut()) {
            let matches = ["algorithm", "name"]
                .iter()
                .any(|k| m.get(*k).and_then(|v| v.as_str()) == Some(segs[1]));
            if matches {
                m.insert(segs[2].to_string(), value.clone());
                hit += 1;
            }
        }
        if hit == 0 {
            return Err(format!(
                "no method has algorithm or name `{}` (the `algorithms` filter may have removed it)",
                segs[1]
            ));
        }
        return Ok(());
    }
    let mut t = table;
    for seg in &segs[..segs.len() - 1] {
        let entry = t
            .entry(seg.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{seg}` in `{path}` is not a table"))?;
    }
    t.insert(segs[segs.len() - 1].to_string(), value);
    Ok(())
}
