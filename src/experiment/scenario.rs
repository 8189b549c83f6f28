//! Scenario files: what one experiment runs, as TOML.
//!
//! ```toml
//! [experiment]            # name, seed, runs, optional timing/description
//! [problem]               # kind = "function" (function, dimension) or "biped"
//! [biped]                 # only with kind = "biped": nepso::biped::BipedConfig
//! [interpretation]        # profile = "literal" | "paper-fit", and any field of
//!                         # nepso::optim::SwarmOptions, which overrides the profile's
//! [[methods]]             # nepso::optim::MethodConfig, one table per method
//! [paper]                 # optional: the paper's values, printed beside ours
//! ```
//!
//! Every table rejects unknown fields. Errors name the file, the field (its
//! key path, e.g. `methods[2].swarm`), the line, and what is allowed.
//!
//! The parsed [`Scenario`] is the resolved one: its `interpretation` is the
//! profile's options with the fields set beside it applied (a file without
//! `profile` starts from the literal profile), and every method parameter
//! left out holds Table 5's value (variant 1's alpha the profile's). So a
//! file that names its profile and one that spells out the same fields
//! parse, hash and run alike.

use crate::biped::BipedConfig;
pub use crate::optim::start::Seeding;
use crate::optim::{InterpretationSpec, MethodConfig, Profile, SwarmOptions};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// A whole scenario file, resolved (see the module docs): it serialises
/// without `profile`, so [`LoadedScenario::content_hash`] is the hash of
/// what runs, whichever way the file says it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "ScenarioText")]
pub struct Scenario {
    /// Name, seed, number of runs.
    pub experiment: ExperimentSection,
    /// What is optimised.
    pub problem: ProblemSection,
    /// The biped settings (only with `problem.kind = "biped"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub biped: Option<BipedConfig>,
    /// Interpretation options shared by the swarm methods: the profile's,
    /// with the fields the file sets.
    #[serde(default)]
    pub interpretation: SwarmOptions,
    /// The methods compared, in the order of every output, with Table 5's
    /// values for the parameters the file leaves out.
    pub methods: Vec<MethodConfig>,
    /// The paper's values, to print beside ours.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paper: Option<PaperSection>,
}

/// A scenario file as written: `[interpretation]` may name a profile and
/// methods may leave parameters out. Parsed with the derive, so every
/// error keeps its place in the file; [`Scenario`] is its resolution.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioText {
    experiment: ExperimentSection,
    problem: ProblemSection,
    #[serde(default)]
    biped: Option<BipedConfig>,
    #[serde(default)]
    interpretation: InterpretationSpec,
    methods: Vec<MethodConfig>,
    #[serde(default)]
    paper: Option<PaperSection>,
}

impl From<ScenarioText> for Scenario {
    fn from(t: ScenarioText) -> Self {
        // A file that names no profile is literal: every scenario written
        // before profiles existed keeps its meaning and its hash.
        let (profile, interpretation) = t.interpretation.resolve(Profile::Literal);
        Scenario {
            experiment: t.experiment,
            problem: t.problem,
            biped: t.biped,
            interpretation,
            methods: t
                .methods
                .into_iter()
                .map(|m| m.with_defaults(profile))
                .collect(),
            paper: t.paper,
        }
    }
}

/// `[experiment]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentSection {
    /// Output folder name under `results/`: segments of `A-Za-z0-9._-`
    /// separated by `/` (e.g. `quick/table6-rosenbrock`).
    pub name: String,
    /// The scenario seed; run r of method m uses `seed::run_rng(seed, m, r)`.
    pub seed: u64,
    /// Runs per method (>= 1).
    pub runs: usize,
    /// Whether `summary.csv` reports the wall-clock `mean_time_us` (the one
    /// non-reproducible number). Default `true`.
    #[serde(default = "default_true")]
    pub timing: bool,
    /// Free text shown by `nepso scenarios`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Where the initial swarms come from: `"independent"` (each method its
    /// own stream; the default, which keeps every result written before this
    /// field existed) or `"paired"` (run r of every method with the same
    /// swarm size and box starts from the same swarm). Left out of the
    /// content hash at its default, so older output folders stay valid.
    #[serde(default, skip_serializing_if = "Seeding::is_independent")]
    pub seeding: Seeding,
}

fn default_true() -> bool {
    true
}

/// What kind of problem a scenario optimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProblemKind {
    /// A test function of `nepso::functions` (minimised).
    Function,
    /// The CPG parameter search of the biped (maximised).
    Biped,
}

/// `[problem]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemSection {
    /// `"function"` or `"biped"`.
    pub kind: ProblemKind,
    /// The test function's name (kind = "function").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub function: Option<String>,
    /// The test function's dimension (kind = "function").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimension: Option<usize>,
}

/// `[paper]`: the published numbers for this experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperSection {
    /// Where they come from, e.g. "Table 6".
    pub source: String,
    /// What the value is, e.g. "mean best fitness over 50 runs".
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Per method label (as in `[[methods]]`).
    #[serde(default)]
    pub values: BTreeMap<String, PaperValue>,
}

/// The paper's numbers for one method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperValue {
    /// Mean best fitness (Tables 6–9) or final fitness (Table 11).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// Average time per run in microseconds (Tables 6, 8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_us: Option<f64>,
}

/// A scenario error: the file, the field, the line if known, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The scenario file.
    pub file: PathBuf,
    /// The key path of the offending field (e.g. `methods[1].swarm`), empty
    /// when the file as a whole is wrong.
    pub field: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if self.field.is_empty() {
            write!(f, ": {}", self.message)
        } else {
            write!(f, ": field `{}`: {}", self.field, self.message)
        }
    }
}

/// A parsed and validated scenario with its source text.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// Where it was read from.
    pub path: PathBuf,
    /// The file's text (copied into the output folder).
    pub text: String,
    /// The parsed content.
    pub scenario: Scenario,
}

/// The table of a scenario that holds the interpretation options.
pub const INTERPRETATION: &str = "interpretation";

/// The dotted key path of option `o` in a scenario
/// (`interpretation.bandwidth_h`), as sweep files and error messages spell
/// it: the one place where an option's name becomes a TOML key.
pub fn option_path(o: crate::optim::OptionName) -> String {
    format!("{INTERPRETATION}.{}", o.name())
}

/// The dotted key path of field `field` of the methods selected by
/// `selector` (an algorithm or a method label): `methods.nepso.k`.
pub fn method_path(selector: &str, field: &str) -> String {
    format!("methods.{selector}.{field}")
}

/// The folder under which runs and sweeps write by default, each into
/// its own `<name>/`.
pub const RESULTS: &str = "results";

/// The `*.toml` files of `dir`, sorted, not recursive.
pub fn toml_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir)? {
        let p = e?.path();
        if p.extension().is_some_and(|x| x == "toml") && p.is_file() {
            v.push(p);
        }
    }
    v.sort();
    Ok(v)
}

impl LoadedScenario {
    /// Read, parse and validate a scenario file (structure only: building the
    /// problem and the solvers is [`crate::experiment::Experiment::build`]).
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.to_path_buf(),
            field: String::new(),
            line: None,
            message: format!("cannot read the file: {e}"),
        })?;
        Self::from_text(path, text)
    }

    /// Parse and validate `text`, reporting errors against `path`.
    pub fn from_text(path: &Path, text: String) -> Result<Self, ScenarioError> {
        if let Ok(t) = toml::from_str::<toml::Table>(&text) {
            if t.contains_key("sweep") {
                return Err(ScenarioError {
                    file: path.to_path_buf(),
                    field: "sweep".into(),
                    line: locate(&text, "sweep", ""),
                    message:
                        "this file is a sweep (it has a [sweep] table): run it with `nepso sweep`"
                            .into(),
                });
            }
        }
        let scenario: Scenario = toml::from_str(&text).map_err(|e| {
            let (field, line) = match e.span() {
                Some(span) => {
                    let (f, l) = key_path_at(&text, span.start);
                    (f, Some(l))
                }
                None => (String::new(), None),
            };
            ScenarioError {
                file: path.to_path_buf(),
                field,
                line,
                message: e.message().trim().to_string(),
            }
        })?;
        let loaded = LoadedScenario {
            path: path.to_path_buf(),
            text,
            scenario,
        };
        loaded.validate()?;
        Ok(loaded)
    }

    /// An error about `table.key`, located in the file if possible.
    pub fn error(&self, table: &str, key: &str, message: impl Into<String>) -> ScenarioError {
        let field = if key.is_empty() {
            table.to_string()
        } else if table.is_empty() {
            key.to_string()
        } else {
            format!("{table}.{key}")
        };
        ScenarioError {
            file: self.path.clone(),
            line: locate(&self.text, table, key),
            field,
            message: message.into(),
        }
    }

    /// The stable hash of the parsed content (not the text: comments and
    /// layout may change; any value may not). Stored in an output folder so a
    /// resume or a merge refuses to mix different scenarios.
    pub fn content_hash(&self) -> String {
        // serde_json of the parsed structs: fields in declaration order, maps
        // sorted (BTreeMap), floats shortest round-trip, so the bytes and the
        // FNV-1a hash are stable.
        let json = serde_json::to_string(&self.scenario).expect("a scenario serialises");
        format!("{:016x}", crate::seed::fnv1a(&json))
    }

    /// The folder a run writes to unless told otherwise:
    /// `results/<experiment.name>`.
    pub fn default_out(&self) -> PathBuf {
        Path::new(RESULTS).join(&self.scenario.experiment.name)
    }

    /// One line for listings: name, problem, runs and methods (and the
    /// description on a second line).
    pub fn describe(&self) -> String {
        let s = &self.scenario;
        let problem = match &s.problem.function {
            Some(f) => format!("{f} {}-D", s.problem.dimension.unwrap_or(0)),
            None => "biped CPG search".to_string(),
        };
        let methods: Vec<&str> = s.methods.iter().map(|m| m.name.as_str()).collect();
        format!(
            "{}: {problem}, {} runs x [{}]{}",
            s.experiment.name,
            s.experiment.runs,
            methods.join(", "),
            s.experiment
                .description
                .as_ref()
                .map(|d| format!("\n    {d}"))
                .unwrap_or_default()
        )
    }

    /// Range checks after parsing.
    fn validate(&self) -> Result<(), ScenarioError> {
        let s = &self.scenario;
        validate_name(&s.experiment.name).map_err(|m| self.error("experiment", "name", m))?;
        match s.problem.kind {
            ProblemKind::Function => {
                if s.problem.function.is_none() {
                    return Err(self.error(
                        "problem",
                        "function",
                        "missing: kind = \"function\" needs a function name (e.g. \"rosenbrock\")",
                    ));
                }
                // Its range is checked by the limits' owner (`limits::check`).
                if s.problem.dimension.is_none() {
                    return Err(self.error(
                        "problem",
                        "dimension",
                        "missing: kind = \"function\" needs a dimension >= 1",
                    ));
                }
                if s.biped.is_some() {
                    return Err(self.error(
                        "biped",
                        "",
                        "a [biped] table is only allowed with problem.kind = \"biped\"",
                    ));
                }
            }
            ProblemKind::Biped => {
                if s.problem.function.is_some() {
                    return Err(self.error(
                        "problem",
                        "function",
                        "not allowed with kind = \"biped\" (the [biped] table configures it)",
                    ));
                }
                if s.problem.dimension.is_some() {
                    return Err(self.error(
                        "problem",
                        "dimension",
                        "not allowed with kind = \"biped\" (the CPG parameter vector fixes it)",
                    ));
                }
            }
        }
        if s.methods.is_empty() {
            return Err(self.error("", "methods", "at least one [[methods]] table is needed"));
        }
        for (i, m) in s.methods.iter().enumerate() {
            let table = format!("methods[{i}]");
            if m.name.trim().is_empty() {
                return Err(self.error(&table, "name", "must not be empty"));
            }
            if m.name.contains(['\n', '\r', '"']) {
                return Err(self.error(&table, "name", "must not contain quotes or newlines"));
            }
            if s.methods[..i].iter().any(|o| o.name == m.name) {
                return Err(self.error(
                    &table,
                    "name",
                    format!(
                        "`{}` is used by an earlier method; names must be unique",
                        m.name
                    ),
                ));
            }
        }
        if let Some(paper) = &s.paper {
            for key in paper.values.keys() {
                if !s.methods.iter().any(|m| &m.name == key) {
                    let names: Vec<_> = s.methods.iter().map(|m| m.name.as_str()).collect();
                    return Err(self.error(
                        "paper.values",
                        key,
                        format!("no method is called `{key}`; allowed: {names:?}"),
                    ));
                }
            }
        }
        let dimension = match s.problem.kind {
            ProblemKind::Function => s.problem.dimension,
            ProblemKind::Biped => None,
        };
        super::limits::check(super::limits::Sizes {
            runs: s.experiment.runs,
            dimension,
            biped: s.biped.as_ref(),
            methods: &s.methods,
            options: &s.interpretation,
        })
        .map_err(|e| self.error(&e.table, e.key, e.message))
    }
}

fn validate_name(name: &str) -> Result<(), String> {
    let ok = !name.is_empty()
        && name.split('/').all(|seg| {
            !seg.is_empty()
                && seg != "."
                && seg != ".."
                && seg
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
        });
    if ok {
        Ok(())
    } else {
        Err(format!(
            "`{name}` is not allowed: use segments of letters, digits, `.`, `_`, `-` separated by `/` (it names the folder under results/)"
        ))
    }
}

/// Walk the lines of a TOML text, calling `visit(table_path, key, line_no)`
/// for every `key = value` line and `visit(table_path, "", line_no)` for every
/// header. Array-of-tables headers get an index (`methods[2]`). This is a
/// line-level reading, enough to point at the field of an error.
fn walk(text: &str, mut visit: impl FnMut(&str, &str, usize) -> bool) {
    let mut table = String::new();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if let Some(rest) = line.strip_prefix("[[") {
            let name = rest.split("]]").next().unwrap_or("").trim().to_string();
            let n = counts.entry(name.clone()).or_insert(0);
            table = format!("{name}[{n}]");
            *n += 1;
            if visit(&table, "", i + 1) {
                return;
            }
        } else if let Some(rest) = line.strip_prefix('[') {
            let name = rest.split(']').next().unwrap_or("").trim();
            // A sub-table of the latest array element, e.g. [methods.extra].
            table = name
                .split('.')
                .map(|s| s.trim().trim_matches('"').to_string())
                .collect::<Vec<_>>()
                .join(".");
            if let Some((head, _)) = table.split_once('.') {
                if let Some(n) = counts.get(head) {
                    table = format!("{head}[{}]{}", n - 1, &table[head.len()..]);
                }
            }
            if visit(&table, "", i + 1) {
                return;
            }
        } else if let Some((key, _)) = line.split_once('=') {
            let key = key.trim().trim_matches('"').trim_matches('\'');
            if visit(&table, key, i + 1) {
                return;
            }
        }
    }
}

/// The key path and 1-based line at byte `offset` of `text`.
fn key_path_at(text: &str, offset: usize) -> (String, usize) {
    let target = text[..offset.min(text.len())].matches('\n').count() + 1;
    let mut found = (String::new(), target);
    walk(text, |table, key, line| {
        if line > target {
            return true;
        }
        found = if key.is_empty() {
            (table.to_string(), target)
        } else if line == target {
            let path = if table.is_empty() {
                key.to_string()
            } else {
                format!("{table}.{key}")
            };
            (path, target)
        } else {
            (table.to_string(), target)
        };
        false
    });
    found
}

/// The line of `key` in `table` (or of the table header when `key` is empty).
fn locate(text: &str, table: &str, key: &str) -> Option<usize> {
    let mut found = None;
    let mut header = None;
    walk(text, |t, k, line| {
        if t == table {
            if k.is_empty() && header.is_none() {
                header = Some(line);
            } else if k == key {
                found = Some(line);
                return true;
            }
        }
        false
    });
    found.or(header)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "[experiment]\nname = \"x\"\nseed = 1\nruns = 2\n\n[problem]\nkind = \"function\"\nfunction = \"sphere\"\ndimension = 3\n\n[[methods]]\nname = \"a\"\nalgorithm = \"random\"\nswarm = 4\ngenerations = 5\n\n[[methods]]\nname = \"b\"\nalgorithm = \"random\"\nswarm = 4\ngenerations = 5\n";

    #[test]
    fn key_paths_name_array_elements() {
        let off = TEXT.rfind("generations").unwrap();
        assert_eq!(
            key_path_at(TEXT, off),
            ("methods[1].generations".into(), 21)
        );
        let off = TEXT.find("seed").unwrap();
        assert_eq!(key_path_at(TEXT, off), ("experiment.seed".into(), 3));
        assert_eq!(locate(TEXT, "methods[0]", "name"), Some(12));
        assert_eq!(locate(TEXT, "problem", "nope"), Some(6));
    }

    #[test]
    fn names_are_folder_safe() {
        assert!(validate_name("quick/table6-rosenbrock").is_ok());
        assert!(validate_name("a b").is_err());
        assert!(validate_name("../x").is_err());
        assert!(validate_name("a//b").is_err());
        assert!(validate_name("").is_err());
    }

    #[test]
    fn hash_ignores_comments_but_not_values() {
        let p = Path::new("t.toml");
        let a = LoadedScenario::from_text(p, TEXT.to_string()).unwrap();
        let b = LoadedScenario::from_text(p, format!("# comment\n{TEXT}")).unwrap();
        let c = LoadedScenario::from_text(p, TEXT.replace("seed = 1", "seed = 2")).unwrap();
        assert_eq!(a.content_hash(), b.content_hash());
        assert_ne!(a.content_hash(), c.content_hash());
    }

    #[test]
    fn errors_name_file_field_and_line() {
        let p = Path::new("bad.toml");
        let e = LoadedScenario::from_text(p, TEXT.replace("runs = 2", "runs = 0")).unwrap_err();
        assert_eq!(e.field, "experiment.runs");
        assert_eq!(e.line, Some(4));
        assert!(e
            .to_string()
            .starts_with("bad.toml:4: field `experiment.runs`"));
        let e = LoadedScenario::from_text(p, TEXT.replace("seed = 1", "seed = 1\nsed = 3"))
            .unwrap_err();
        assert_eq!(e.field, "experiment.sed", "{e}");
        assert!(e.message.contains("unknown field"), "{e}");
        let e =
            LoadedScenario::from_text(p, TEXT.replace("runs = 2", "runs = \"two\"")).unwrap_err();
        assert_eq!(e.field, "experiment.runs", "{e}");
    }
}
