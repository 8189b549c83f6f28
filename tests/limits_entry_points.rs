//! Every size limit has one owner (`nepso::optim::limits` for a method's
//! swarm, generations, K and M and the dimension; `experiment::limits` for
//! the runs), and each way a run is built reports a value out of range in
//! the same words: the library (`build_solver`, `Session`) and the command
//! line (`nepso check` of a scenario). The Python package is the third
//! entry point: `python/tests/test_limits.py` compares its messages with
//! the command line's.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::optim::limits::{Limit, LIMITS};
use nepso::optim::session::{Session, SessionError};
use nepso::optim::{build_solver, Algorithm, Bounds, Direction, MethodConfig, Profile};
use std::process::Command;

/// A scenario with one NEPSO method in `dim` dimensions; `set` edits it.
fn scenario(dim: usize, swarm: usize, generations: usize, k: usize, m: usize) -> String {
    format!(
        "[experiment]\nname = \"limits\"\nseed = 1\nruns = 2\n\n[problem]\nkind = \"function\"\n\
         function = \"sphere\"\ndimension = {dim}\n\n[[methods]]\nname = \"NEPSO\"\n\
         algorithm = \"nepso\"\nswarm = {swarm}\ngenerations = {generations}\nk = {k}\nm = {m}\n"
    )
}

/// What `nepso check` says of `text`: the message after the field.
fn cli_message(text: &str, field: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_nepso"))
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success(), "`nepso check` accepted {field}");
    // `check` prints `FAIL <file>:<line>: field `...`: <message>`.
    let err = String::from_utf8_lossy(&out.stdout).into_owned();
    let key = format!("{field}`: ");
    let i = err
        .find(&key)
        .unwrap_or_else(|| panic!("no `{field}` in: {err}"));
    err[i + key.len()..]
        .lines()
        .next()
        .unwrap()
        .trim()
        .to_string()
}

/// What the library says when method field `l.field` is `v`.
fn library_message(l: &Limit, v: usize) -> String {
    let mut m = MethodConfig::table5(Algorithm::Nepso);
    let mut dim = 3;
    match l.field {
        "swarm" => m.swarm = v,
        "generations" => m.generations = v,
        "k" => m.k = Some(v),
        "m" => m.m = Some(v),
        "dimension" => dim = v,
        other => panic!("a limit of this module's table that the test does not know: {other}"),
    }
    let e = if l.field == "dimension" {
        // The box's length is the session's to check (a box of no
        // dimension is refused by `Bounds` before that).
        let b = Bounds::uniform(dim, -1.0, 1.0).unwrap();
        match Session::new(
            m,
            Profile::Literal.options(),
            b,
            Direction::Minimize,
            nepso::seed::run_rng(1, "x", 0),
        ) {
            Err(SessionError::Config(e)) => e,
            other => panic!("the session accepted dimension {dim}: {:?}", other.err()),
        }
    } else {
        build_solver(&m, &Profile::Literal.options())
            .err()
            .expect("build_solver refuses it")
    };
    assert_eq!(e.field, l.field);
    e.message
}

#[test]
fn every_limit_gives_the_same_message_through_the_library_and_the_cli() {
    let base = (3, 10, 5, 3, 20);
    for l in LIMITS {
        let mut values = vec![l.max + 1];
        if l.field != "dimension" {
            values.push(l.min - 1);
        }
        for v in values {
            let (mut d, mut s, mut g, mut k, mut m) = base;
            match l.field {
                "swarm" => s = v,
                "generations" => g = v,
                "k" => k = v,
                "m" => m = v,
                "dimension" => d = v,
                _ => unreachable!(),
            }
            let field = if l.field == "dimension" {
                "problem.dimension".to_string()
            } else {
                format!("methods[0].{}", l.field)
            };
            let cli = cli_message(&scenario(d, s, g, k, m), &field);
            let lib = library_message(&l, v);
            assert_eq!(cli, lib, "{} = {v}", l.field);
        }
    }
    // The dimension's minimum: the scenario says it in the same words as
    // the owner's check.
    let cli = cli_message(&scenario(0, 10, 5, 3, 20), "problem.dimension");
    assert_eq!(cli, nepso::optim::limits::check_dimension(0).unwrap_err());
}

#[test]
fn the_run_count_has_its_limits_in_one_place() {
    use nepso::experiment::limits::MAX_RUNS;
    for (runs, said) in [
        (0, "0 is below the minimum 1".to_string()),
        (
            MAX_RUNS + 1,
            format!("{} is above the maximum {MAX_RUNS}", MAX_RUNS + 1),
        ),
    ] {
        let text = scenario(3, 10, 5, 3, 20).replace("runs = 2", &format!("runs = {runs}"));
        let cli = cli_message(&text, "experiment.runs");
        assert!(cli.starts_with(&said), "{cli}");
    }
}
