//! The `nepso` binary as the tests start it: one way to run it and one
//! failure message (its arguments, stdout and stderr).

use std::path::Path;
use std::process::{Command, Output};

/// `nepso ARGS` in `dir` (`None`: the test's own working directory),
/// whatever its exit status.
pub fn nepso_in(dir: Option<&Path>, args: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_nepso"));
    if let Some(d) = dir {
        c.current_dir(d);
    }
    c.args(args).output().expect("the nepso binary runs")
}

/// `nepso ARGS`, whatever its exit status.
pub fn nepso(args: &[&str]) -> Output {
    nepso_in(None, args)
}

/// stdout, then stderr.
pub fn said(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// `nepso ARGS` in `dir`, which must succeed: its (stdout, stderr).
pub fn ok_in(dir: Option<&Path>, args: &[&str]) -> (String, String) {
    let o = nepso_in(dir, args);
    assert!(o.status.success(), "nepso {args:?} failed:\n{}", said(&o));
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `nepso ARGS`, which must succeed: its stdout.
pub fn ok(args: &[&str]) -> String {
    ok_in(None, args).0
}
