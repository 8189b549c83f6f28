//! A tiny CPG search (variant 3 and NEPSO, 2 seeds, T_pre 0.1 s): seconds
//! to run, with both eq. 27 and eq. 28 branches among its evaluations.

/// The scenario's text (`nepso run` reads it from a file).
pub const BIPED: &str = r#"
[experiment]
name = "tiny-biped"
seed = 3
runs = 2
timing = false

[problem]
kind = "biped"

[biped]
isolate = false

[biped.sim]
t_pre = 0.1

[interpretation]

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
"#;
