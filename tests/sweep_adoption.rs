//! `nepso sweep` of a tiny adoption sweep (`[sweep.adoption]`), through the
//! command line: two candidates of a tiny CPG search, a prior block, the
//! context rows (a `nepso run` folder and a pycma folder) and a functions
//! block. The tables are written with one row per candidate × method, the
//! p values follow the counts and finals in the rows, the power, functions
//! and context tables and the figures are there, and the decision is the
//! rule's.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::ok_in;
use crate::support::tiny::robot_tables;
use crate::support::tiny::BIPED;
use nepso::stats::fisher_exact_greater;

const PRIOR: &str = r#"
[sweep]
name = "prior"
folders = true
include_base = false
seed = 5
runs = 2

[sweep.bases]
robot = "tiny-base.toml"

[[sweep.cases]]
name = "leader"
"interpretation.sampling" = "bounding_box"
"#;

const CONTEXT: &str = concat!(
    r#"
[experiment]
name = "adoption-context"
seed = 9
runs = 2
seeding = "paired"
"#,
    robot_tables!(),
    r#"
[[methods]]
name = "CMA-ES (not in paper)"
algorithm = "cmaes"
swarm = 4
generations = 3
sigma0 = 0.25

[[methods]]
name = "Random search (not in paper)"
algorithm = "random"
swarm = 4
generations = 3
"#
);

const SPHERE: &str = r#"
[experiment]
name = "tiny-sphere"
seed = 1
runs = 4

[problem]
kind = "function"
function = "sphere"
dimension = 2

[interpretation]
profile = "paper-fit"

[[methods]]
name = "PSO Variant 3"
algorithm = "variant3"
swarm = 6
generations = 5

[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 6
generations = 5
k = 3
m = 12

[paper]
source = "a made-up table"
quantity = "mean best fitness"

[paper.values]
"PSO Variant 3" = { value = 1.0 }
"NEPSO" = { value = 0.5 }
"#;

const FUNCTIONS: &str = r#"
[sweep]
name = "adoption-functions"
seed = 4
runs = 4
seeding = "paired"

[sweep.bases]
sphere = "tiny-sphere.toml"

[[sweep.claims]]
kind = "best"
name = "sphere_nepso_best"
base = "sphere"
method = "NEPSO"
"#;

const ADOPTION: &str = r#"
[sweep]
name = "cpg/adoption"
folders = true
include_base = false
table69 = "adoption-functions.toml"
seed = 9
runs = 2
seeding = "paired"

[sweep.bases]
robot = "tiny-base.toml"

[[sweep.cases]]
name = "C1"
"interpretation.sampling" = "bounding_box"

[[sweep.cases]]
name = "C2"
"interpretation.profile" = "paper-fit"
"interpretation.sampling" = "bounding_box"

[sweep.adoption]
first = "C1"
second = "C2"
context = "adoption-context.toml"
pycma = "cpg/pycma"
prior = { sweep = "prior.toml", reading = "leader" }
"#;

fn rows(text: &str) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    r.records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect()
}

#[test]
fn an_adoption_sweep_writes_its_tables_and_decides_by_the_rule() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    for (f, text) in [
        ("tiny-base.toml", BIPED),
        ("prior.toml", PRIOR),
        ("adoption-context.toml", CONTEXT),
        ("tiny-sphere.toml", SPHERE),
        ("adoption-functions.toml", FUNCTIONS),
        ("adoption.toml", ADOPTION),
    ] {
        std::fs::write(dir.join(f), text).unwrap();
    }
    // A pycma folder as examples/python/pycma_biped.py writes it (made-up
    // values: this test reads them, it does not check pycma).
    let pycma = dir.join("results/cpg/pycma");
    std::fs::create_dir_all(&pycma).unwrap();
    std::fs::write(
        pycma.join("runs.csv"),
        "run,seed,pycma_seed,evaluations,final,tag,torso_x,s_max\n\
         0,1,2,12,20.5,eq28,0.1,0.0\n1,3,4,12,-1.0,eq27,,\n",
    )
    .unwrap();
    std::fs::write(
        pycma.join("curves.csv"),
        "run,generation,evaluations,best_fitness\n0,1,4,1\n0,2,8,3\n0,3,12,20.5\n\
         1,1,4,-3\n1,2,8,-2\n1,3,12,-1\n",
    )
    .unwrap();
    ok_in(Some(dir), &["sweep", "prior.toml", "-q"]);
    ok_in(Some(dir), &["run", "adoption-context.toml", "-q"]);
    let (summary, err) = ok_in(Some(dir), &["sweep", "adoption.toml", "-q"]);
    let out = dir.join("results/cpg");
    let read = |f: &str| std::fs::read_to_string(out.join(f)).unwrap();

    // One row per candidate × method.
    let table = read("adoption.csv");
    assert_eq!(
        table.lines().next().unwrap(),
        "candidate,method,seeds,eq28_runs,walk_runs,median_final,fisher_p,mannwhitney_p,\
         table69_fit,passes,decides"
    );
    let t = rows(&table);
    let names: Vec<(&str, &str)> = t.iter().map(|r| (&*r[0], &*r[1])).collect();
    assert_eq!(
        names,
        [
            ("C1", "PSO Variant 3"),
            ("C1", "NEPSO"),
            ("C2", "PSO Variant 3"),
            ("C2", "NEPSO"),
        ]
    );
    let c1_passes = t[1][9] == "yes";
    for pair in t.chunks(2) {
        let (pso, nep) = (&pair[0], &pair[1]);
        let n = |r: &Vec<String>, c: usize| r[c].parse::<u64>().unwrap();
        // T1's p is Fisher's on the two eq. 28 counts of the rows.
        let p: f64 = pso[6].parse().unwrap();
        assert_eq!(
            p,
            fisher_exact_greater(n(nep, 3), n(nep, 2), n(pso, 3), n(pso, 2))
        );
        assert!(nep[6].is_empty() && nep[7].is_empty());
        // NEPSO's row passes iff its one PSO row does.
        assert_eq!(nep[9], pso[9]);
        // Both candidates' rows carry the candidate's functions fit.
        assert!(!pso[8].is_empty() && pso[8] == nep[8]);
    }
    // C1 always decides; C2 only if C1 passes.
    assert_eq!(t[0][10], "yes");
    assert_eq!(t[2][10], if c1_passes { "yes" } else { "no" });

    let power = rows(&read("adoption-power.csv"));
    let kinds: Vec<(&str, &str)> = power.iter().map(|r| (&*r[0], &*r[1])).collect();
    assert_eq!(
        kinds,
        [
            ("T1", "design"),
            ("T1", "C1"),
            ("T1", "C2"),
            ("T2", "design")
        ]
    );
    for r in &power {
        let v: f64 = if r[0] == "T1" && r[1] != "design" {
            r[6].parse().unwrap_or(1.0)
        } else {
            r[5].parse().unwrap()
        };
        assert!((0.0..=1.0).contains(&v), "{r:?}");
    }

    let functions = read("adoption-functions.csv");
    assert!(functions.starts_with(
        "reading,fit,n_fit,claims_at_p05,sphere_nepso_best,sphere_nepso_best_p,passes\n"
    ));
    let f = rows(&functions);
    let readings: Vec<&str> = f.iter().map(|r| &*r[0]).collect();
    assert_eq!(readings, ["base", "C1", "C2"]);
    assert!(f[0][6].is_empty() && f[1][6].is_empty());
    assert!(f[2][6] == "yes" || f[2][6] == "no");

    let context = rows(&read("adoption-context.csv"));
    let methods: Vec<&str> = context.iter().map(|r| &*r[0]).collect();
    assert_eq!(
        methods,
        [
            "NEPSO",
            "NEPSO",
            "CMA-ES (not in paper)",
            "Random search (not in paper)",
            "pycma (not in paper)",
        ]
    );
    assert_eq!((&*context[0][1], &*context[1][1]), ("C1", "C2"));
    // CMA-ES's evaluations are its 3 generations of 4; pycma's row is its
    // folder's: one eq. 28 run, no walk (0.1 m), median of 20.5 and -1.
    assert_eq!(context[2][3], "12");
    assert_eq!(&context[4][2..7], ["2", "12", "1", "0", "9.75"]);
    assert!(!context[2][9].is_empty() && context[3][9].is_empty());

    for f in [
        "adoption-eq28.svg",
        "adoption-walks.png",
        "adoption-fig17/C1.svg",
        "adoption-fig17/C2.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let fig = read("adoption-fig17/C1.svg");
    assert!(fig.contains("context rows, not in the paper"));
    assert!(summary.contains("Decision: "), "{summary}");
    assert!(err.contains("adoption: "), "{err}");
    if !c1_passes {
        assert!(summary.contains("nothing changes"), "{summary}");
    }

    // Scoring again changes nothing.
    let before = table.clone();
    ok_in(Some(dir), &["sweep", "adoption.toml", "--score-only", "-q"]);
    assert_eq!(read("adoption.csv"), before);
}
