//! A tiny CPG search (variant 3 and NEPSO, 2 seeds, T_pre 0.1 s): seconds
//! to run, with both eq. 27 and eq. 28 branches among its evaluations.

/// The robot tables every tiny biped scenario of the tests shares (the
/// biped in-process, T_pre 0.1 s: short enough that some candidates are
/// still up at T_pre, eq. 28), for `concat!` with a test's own
/// `[experiment]` and `[[methods]]` tables; [`ROBOT`] is the same text.
macro_rules! robot_tables {
    () => {
        r#"
[problem]
kind = "biped"

[biped]
isolate = false

[biped.sim]
t_pre = 0.1

[interpretation]
"#
    };
}
pub(crate) use robot_tables;

/// [`robot_tables!`] as a constant, for `format!`.
pub const ROBOT: &str = robot_tables!();

/// The scenario's text (`nepso run` reads it from a file).
pub const BIPED: &str = concat!(
    r#"
[experiment]
name = "tiny-biped"
seed = 3
runs = 2
timing = false
"#,
    robot_tables!(),
    r#"
[[methods]]
name = "PSO Variant 3"
algorithm = "variant3"
swarm = 3
generations = 3

[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 4
generations = 4
k = 3
m = 8
"#
);
