//! Fuzzing the two parsers a user feeds by hand: scenario files
//! (`LoadedScenario::from_text` then `Experiment::build`, as `nepso check`
//! does) and parameter files (`read_params`, then the vector and its ranges,
//! as `nepso evaluate` does).
//!
//! * Random TOML-shaped text (known and unknown tables and keys, values of
//!   every type, huge, negative and non-finite numbers, stray lines): no
//!   panic, and whatever is accepted satisfies every documented range.
//! * A valid file with one invalid change drawn from a list (each is invalid
//!   by construction): always an error that names the changed field.
//!   The same file with one valid change: accepted.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::biped::BipedProblem;
use nepso::cpg::{ParamSpace, Tau1Range};
use nepso::experiment::limits;
use nepso::experiment::param_file::{read_params, to_vector};
use nepso::experiment::scenario::ProblemKind;
use nepso::experiment::{Experiment, LoadedScenario};
use proptest::prelude::*;
use std::path::Path;

const HEADERS: &[&str] = &[
    "[experiment]",
    "[problem]",
    "[[methods]]",
    "[biped]",
    "[biped.sim]",
    "[biped.model]",
    "[biped.cpg]",
    "[biped.fitness]",
    "[interpretation]",
    "[paper]",
    "[paper.values]",
    "[params]",
    "[[paper]]",
    "[experiment.extra]",
    "[",
];

const KEYS: &[&str] = &[
    "name",
    "seed",
    "runs",
    "timing",
    "description",
    "kind",
    "function",
    "dimension",
    "algorithm",
    "swarm",
    "generations",
    "c1",
    "c2",
    "alpha",
    "k",
    "m",
    "sigma0",
    "t_pre",
    "dt",
    "y_stable",
    "stepper",
    "tau1_range",
    "isolate",
    "bandwidth_h",
    "velocity_clamp",
    "topology",
    "ring_radius",
    "source",
    "center_tau1",
    "hip_c",
    "\"NEPSO\"",
    "bogus",
];

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<i64>().prop_map(|v| v.to_string()),
        (0u64..20).prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        (-1e3f64..1e3).prop_map(|v| format!("{v:?}")),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e400".to_string()),
        Just("10000000000".to_string()),
        Just("true".to_string()),
        Just("\"function\"".to_string()),
        Just("\"biped\"".to_string()),
        Just("\"sphere\"".to_string()),
        Just("\"rosenbrock\"".to_string()),
        Just("\"nepso\"".to_string()),
        Just("\"canonical\"".to_string()),
        Just("\"random\"".to_string()),
        Just("\"cmaes\"".to_string()),
        Just("\"quick\"".to_string()),
        Just("\"narrow\"".to_string()),
        Just("[1, 2.5, \"x\"]".to_string()),
        Just("{ value = 1.0, time_us = -3 }".to_string()),
        "\"[a-z/ ._-]{0,12}\"",
        "\"[^\"\\\\]{0,6}\"",
    ]
}

fn line() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop::sample::select(HEADERS).prop_map(str::to_string),
        8 => (prop::sample::select(KEYS), value()).prop_map(|(k, v)| format!("{k} = {v}")),
        1 => Just("# a comment".to_string()),
        1 => "[^\n]{0,16}",
    ]
}

fn doc() -> impl Strategy<Value = String> {
    prop::collection::vec(line(), 0..40).prop_map(|l| l.join("\n"))
}

/// A scenario's parse and build, as `nepso check` does.
fn check_scenario(text: &str) -> Result<Experiment, String> {
    let loaded = LoadedScenario::from_text(Path::new("fuzz.toml"), text.to_string())
        .map_err(|e| e.to_string())?;
    Experiment::build(loaded).map_err(|e| e.to_string())
}

/// Every documented range holds for an accepted scenario.
fn assert_in_range(exp: &Experiment) {
    let s = exp.scenario();
    assert!((1..=limits::MAX_RUNS).contains(&s.experiment.runs));
    assert!(!s.methods.is_empty());
    for m in &s.methods {
        assert!(!m.name.trim().is_empty());
        assert!(
            (2..=limits::MAX_SWARM).contains(&m.swarm),
            "swarm {}",
            m.swarm
        );
        assert!((1..=limits::MAX_GENERATIONS).contains(&m.generations));
        assert!(m.k.is_none_or(|k| (1..=limits::MAX_K).contains(&k)));
        assert!(m.m.is_none_or(|c| c <= limits::MAX_M));
    }
    match s.problem.kind {
        ProblemKind::Function => {
            let d = s.problem.dimension.expect("a function has a dimension");
            assert!((1..=limits::MAX_DIMENSION).contains(&d));
            assert!(s.biped.is_none());
        }
        ProblemKind::Biped => {
            assert!(s.problem.dimension.is_none());
            let b = s.biped.clone().unwrap_or_default();
            assert!(b.sim.dt > 0.0 && b.sim.t_pre > 0.0);
            assert!(b.sim.t_pre / b.sim.dt <= limits::MAX_EPISODE_STEPS);
        }
    }
}

const SCENARIO: &str = "[experiment]
name = \"fuzz\"
seed = 1
runs = 2

[problem]
kind = \"function\"
function = \"sphere\"
dimension = 3

[[methods]]
name = \"a\"
algorithm = \"nepso\"
swarm = 4
generations = 5
k = 2
m = 10

[[methods]]
name = \"b\"
algorithm = \"canonical\"
swarm = 4
generations = 5
c1 = 1.7
c2 = 1.7
";

/// One change that makes [`SCENARIO`] invalid, and the field the error must
/// name.
const INVALID: &[(&str, &str, &str)] = &[
    ("runs = 2", "runs = 0", "experiment.runs"),
    ("runs = 2", "runs = 10000000000", "experiment.runs"),
    ("runs = 2", "runs = -1", "experiment.runs"),
    ("runs = 2", "runs = 2.5", "experiment.runs"),
    ("seed = 1", "seed = \"one\"", "experiment.seed"),
    ("name = \"fuzz\"", "name = \"../up\"", "experiment.name"),
    ("dimension = 3", "dimension = 0", "problem.dimension"),
    (
        "dimension = 3",
        "dimension = 100000000",
        "problem.dimension",
    ),
    (
        "function = \"sphere\"",
        "function = \"nope\"",
        "problem.function",
    ),
    (
        "swarm = 4\ngenerations = 5\nk",
        "swarm = 10000000000\ngenerations = 5\nk",
        "methods[0].swarm",
    ),
    (
        "swarm = 4\ngenerations = 5\nk",
        "swarm = 1\ngenerations = 5\nk",
        "methods[0].swarm",
    ),
    (
        "generations = 5\nk",
        "generations = 0\nk",
        "methods[0].generations",
    ),
    (
        "generations = 5\nk",
        "generations = 20000000\nk",
        "methods[0].generations",
    ),
    ("k = 2", "k = 1000000000", "methods[0].k"),
    ("m = 10", "m = 1000000000", "methods[0].m"),
    ("c1 = 1.7", "c1 = \"x\"", "methods[1].c1"),
    // Left out, c1 is Table 5's 1.7 (VALID); there but not finite, an error.
    ("c1 = 1.7", "c1 = nan", "methods[1].c1"),
    ("name = \"b\"", "name = \"a\"", "methods[1].name"),
    (
        "algorithm = \"nepso\"",
        "algorithm = \"nepsoo\"",
        "methods[0].algorithm",
    ),
    ("seed = 1", "seed = 1\nsede = 2", "experiment.sede"),
];

/// Changes that keep it valid.
const VALID: &[(&str, &str)] = &[
    ("runs = 2", "runs = 1"),
    ("dimension = 3", "dimension = 1000"),
    (
        "swarm = 4\ngenerations = 5\nk",
        "swarm = 1000\ngenerations = 5\nk",
    ),
    ("generations = 5\nk", "generations = 100000\nk"),
    ("k = 2", "k = 100"),
    ("seed = 1", "seed = 9223372036854775807"),
    ("name = \"fuzz\"", "name = \"quick/fuzz-1.2\""),
    // A method parameter left out takes Table 5's value.
    ("c1 = 1.7\n", ""),
];

const BIPED: &str = "[experiment]
name = \"fuzz-biped\"
seed = 1
runs = 1

[problem]
kind = \"biped\"

[biped.sim]
t_pre = 2.0

[[methods]]
name = \"r\"
algorithm = \"random\"
swarm = 4
generations = 2
";

const BIPED_INVALID: &[(&str, &str, &str)] = &[
    ("t_pre = 2.0", "t_pre = 1e9", "biped.sim.t_pre"),
    ("t_pre = 2.0", "t_pre = -1.0", "biped.sim.t_pre"),
    ("t_pre = 2.0", "t_pre = nan", "biped.sim.t_pre"),
    ("t_pre = 2.0", "t_pre = 2.0\ndt = 0.0", "biped.sim.dt"),
    ("t_pre = 2.0", "t_pre = 2.0\nbogus = 1", "biped.sim.bogus"),
    (
        "kind = \"biped\"",
        "kind = \"biped\"\ndimension = 3",
        "problem.dimension",
    ),
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_scenarios_never_panic_and_accepted_ones_are_in_range(text in doc()) {
        if let Ok(exp) = check_scenario(&text) {
            assert_in_range(&exp);
        }
    }

    #[test]
    fn random_lines_in_a_valid_scenario(lines in prop::collection::vec(line(), 1..4), at in 0usize..30) {
        let mut v: Vec<String> = SCENARIO.lines().map(str::to_string).collect();
        let at = at.min(v.len());
        for (i, l) in lines.into_iter().enumerate() {
            v.insert(at + i, l);
        }
        if let Ok(exp) = check_scenario(&v.join("\n")) {
            assert_in_range(&exp);
        }
    }

    #[test]
    fn one_invalid_change_is_an_error_naming_its_field(
        i in 0..INVALID.len(), j in 0..VALID.len(), which in 0..3u8
    ) {
        let (from, to, field) = INVALID[i];
        prop_assert!(SCENARIO.contains(from));
        let mut text = SCENARIO.replacen(from, to, 1);
        // Plus a valid change elsewhere, when it touches other text.
        let (vf, vt) = VALID[j];
        if which > 0 && !from.contains(vf) && !vf.contains(from) && !to.contains(vf) {
            text = text.replacen(vf, vt, 1);
        }
        let e = check_scenario(&text).err().expect("an invalid scenario is refused");
        prop_assert!(e.contains(&format!("field `{field}`")), "{}\n---\n{}", e, text);
    }

    #[test]
    fn valid_changes_are_accepted(j in 0..VALID.len()) {
        let (from, to) = VALID[j];
        let exp = check_scenario(&SCENARIO.replacen(from, to, 1));
        prop_assert!(exp.is_ok(), "{:?}", exp.err());
    }

    #[test]
    fn one_invalid_biped_change_is_an_error(i in 0..BIPED_INVALID.len()) {
        prop_assert!(check_scenario(BIPED).is_ok());
        let (from, to, field) = BIPED_INVALID[i];
        let e = check_scenario(&BIPED.replacen(from, to, 1)).err().expect("refused");
        prop_assert!(e.contains(&format!("field `{field}`")), "{}", e);
    }
}

/// A parameter file's parse, as `nepso evaluate` does (ranges checked).
fn check_params(dir: &Path, name: &str, text: &str) -> anyhow::Result<Vec<f64>> {
    let path = dir.join(name);
    std::fs::write(&path, text)?;
    let pf = read_params(&path)?;
    let problem = BipedProblem::new(pf.config.unwrap_or_default())?;
    let x = to_vector(problem.space(), &pf.named)?;
    problem.space().check(&x).map_err(anyhow::Error::msg)?;
    Ok(x)
}

/// The centre of every range, as a `[params]` table.
fn valid_params() -> String {
    let space = ParamSpace::new(Tau1Range::Paper);
    let mut s = String::from("[params]\n");
    for p in space.specs() {
        s.push_str(&format!("{} = {:?}\n", p.name, (p.lower + p.upper) / 2.0));
    }
    s
}

fn param_line() -> impl Strategy<Value = String> {
    let names: Vec<String> = ParamSpace::new(Tau1Range::Paper).names();
    prop_oneof![
        (prop::sample::select(names), value()).prop_map(|(k, v)| format!("{k} = {v}")),
        line(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_parameter_files_never_panic(
        lines in prop::collection::vec(param_line(), 0..30), csv in any::<bool>()
    ) {
        let tmp = tempfile::tempdir().unwrap();
        let text = lines.join("\n");
        let (name, text) = if csv {
            ("p.csv", text.replace(" = ", ","))
        } else {
            ("p.toml", text)
        };
        if let Ok(x) = check_params(tmp.path(), name, &text) {
            let space = ParamSpace::new(Tau1Range::Paper);
            prop_assert_eq!(x.len(), space.specs().len());
        }
    }

    #[test]
    fn one_bad_parameter_is_an_error(k in 0usize..26, how in 0u8..6) {
        let tmp = tempfile::tempdir().unwrap();
        let good = valid_params();
        prop_assert!(check_params(tmp.path(), "ok.toml", &good).is_ok());
        let space = ParamSpace::new(Tau1Range::Paper);
        let spec = &space.specs()[k];
        let lines: Vec<&str> = good.lines().collect();
        let line = lines[k + 1];
        let bad = match how {
            0 => good.replacen(line, "", 1),                       // missing
            1 => good.replacen(line, &format!("{} = \"x\"", spec.name), 1), // not a number
            2 => good.replacen(line, &format!("{} = {:?}", spec.name, spec.upper + 1.0), 1),
            3 => good.replacen(line, &format!("{} = nan", spec.name), 1),
            4 => format!("{good}nope_{k} = 1.0\n"),                // unknown name
            _ => format!("{good}[biped.sim]\nt_pre = -{k}.5\n"),   // bad [biped]
        };
        let e = check_params(tmp.path(), "bad.toml", &bad);
        prop_assert!(e.is_err(), "accepted:\n{}", bad);
        let msg = format!("{:#}", e.unwrap_err());
        let names_it = match how {
            4 => msg.contains(&format!("nope_{k}")),
            5 => msg.contains("t_pre"),
            _ => msg.contains(spec.name),
        };
        prop_assert!(names_it, "{}", msg);
    }
}
