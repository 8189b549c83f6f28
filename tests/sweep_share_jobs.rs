//! Folder sweeps with `share_jobs`: a PSO's runs do not depend on any
//! NEPSO-only field (run without sharing, every PSO's curves are the same
//! in every reading that changes only NEPSO's fields), so a reading that
//! changes only those fields runs NEPSO alone and borrows the PSOs' runs
//! from the first reading that has them; a reading that changes a shared
//! option runs every method; a reading with no job of its own is refused.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::study::sweep::folders::FolderReading;
use nepso::study::sweep::{folder_readings, run_folders, table11, FolderOptions, Sweep};
use std::path::Path;

fn scenario(share: bool, extra_cases: &str) -> String {
    format!(
        r#"
[experiment]
name = "tiny-share"
seed = 1
runs = 1
{robot}
[[methods]]
name = "Canonical PSO"
algorithm = "canonical"
swarm = 4
generations = 3
c1 = 1.7
c2 = 1.7

[[methods]]
name = "PSO Variant 1"
algorithm = "variant1"
swarm = 4
generations = 3
c1 = 1.7
c2 = 1.7
alpha = 1.66

[[methods]]
name = "PSO Variant 2"
algorithm = "variant2"
swarm = 4
generations = 3
c1 = 1.7
c2 = 1.7

[[methods]]
name = "PSO Variant 3"
algorithm = "variant3"
swarm = 3
generations = 3

[[methods]]
name = "NEPSO"
algorithm = "nepso"
swarm = 4
generations = 3
k = 3
m = 6

[sweep]
folders = true
share_jobs = {share}
seed = 9
runs = 2

# Every NEPSO-only field away from its default.
[[sweep.cases]]
name = "nepso-fields"
"interpretation.sampling" = "entries"
"interpretation.bandwidth" = "scott"
"interpretation.bandwidth_h" = 0.3
"interpretation.e_best" = "per_particle"
"interpretation.when_full" = "switch_eq17"
"interpretation.nepso_rule" = "eq17_plus_ebest"
"methods.nepso.k" = 5
"methods.nepso.m" = 4

[[sweep.cases]]
name = "around"
"interpretation.sampling" = "around_entries"
"interpretation.bandwidth_h" = 0.05
{extra_cases}
"#,
        robot = crate::support::tiny::ROBOT
    )
}

fn run(dir: &Path, text: &str) -> Vec<FolderReading> {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("sweep.toml");
    std::fs::write(&path, text).unwrap();
    let sw = Sweep::load(&path).unwrap();
    let readings = folder_readings(&sw, &dir.join("out"), None).unwrap();
    let outcome = run_folders(
        &readings,
        &FolderOptions {
            threads: Some(2),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!outcome.interrupted);
    readings
}

/// The rows of `method` in a reading folder's curves.csv.
fn curve_rows(dir: &Path, method: &str) -> Vec<String> {
    std::fs::read_to_string(dir.join("curves.csv"))
        .unwrap()
        .lines()
        .filter(|l| l.starts_with(&format!("{method},")))
        .map(String::from)
        .collect()
}

const PSOS: [&str; 4] = [
    "Canonical PSO",
    "PSO Variant 1",
    "PSO Variant 2",
    "PSO Variant 3",
];

#[test]
fn pso_runs_do_not_depend_on_nepso_only_fields_and_are_shared() {
    let tmp = tempfile::tempdir().unwrap();
    // Without sharing: every reading runs every method.
    let plain = run(&tmp.path().join("plain"), &scenario(false, ""));
    for r in &plain {
        assert_eq!(r.exp.scenario().methods.len(), 5);
    }
    let base = &plain[0];
    assert_eq!(base.spec.name, "base");
    for r in &plain[1..] {
        for m in PSOS {
            let (a, b) = (curve_rows(&base.dir, m), curve_rows(&r.dir, m));
            assert_eq!(a.len(), 2 * 3);
            assert_eq!(a, b, "{m} in `{}`", r.spec.name);
        }
        // NEPSO itself does change (else the fields would be dead).
        assert_ne!(
            curve_rows(&base.dir, "NEPSO"),
            curve_rows(&r.dir, "NEPSO"),
            "`{}`",
            r.spec.name
        );
    }
    // With sharing: the same scores from a fraction of the runs.
    let shared = run(&tmp.path().join("shared"), &scenario(true, ""));
    assert_eq!(shared[0].exp.scenario().methods.len(), 5);
    for r in &shared[1..] {
        let own: Vec<&str> = r
            .exp
            .scenario()
            .methods
            .iter()
            .map(|m| m.name.as_str())
            .collect();
        assert_eq!(own, ["NEPSO"], "`{}`", r.spec.name);
        for m in &r.methods {
            let expected = if m.config.name == "NEPSO" {
                r.spec.name.as_str()
            } else {
                "base"
            };
            assert_eq!(m.owner, expected);
        }
    }
    for (a, b) in plain.iter().zip(&shared) {
        let sa = table11::score_reading(a, false).unwrap().unwrap();
        let sb = table11::score_reading(b, false).unwrap().unwrap();
        assert_eq!(sa, sb, "`{}`", a.spec.name);
    }
}

#[test]
fn a_shared_option_reruns_every_method_and_a_duplicate_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("sweep.toml");
    let text = scenario(
        true,
        "\n[[sweep.cases]]\nname = \"reflect\"\n\"interpretation.bounds\" = \"reflect\"\n",
    );
    std::fs::write(&path, &text).unwrap();
    let sw = Sweep::load(&path).unwrap();
    let readings = folder_readings(&sw, &tmp.path().join("out"), None).unwrap();
    let reflect = readings.iter().find(|r| r.spec.name == "reflect").unwrap();
    assert_eq!(reflect.exp.scenario().methods.len(), 5);
    assert!(reflect.methods.iter().all(|m| m.owner == "reflect"));
    // `fixed` h = 0.1 is the default: the same jobs as `base` throughout.
    let dup = scenario(
        true,
        "\n[[sweep.cases]]\nname = \"same\"\n\"interpretation.bandwidth_h\" = 0.1\n",
    );
    std::fs::write(&path, &dup).unwrap();
    let sw = Sweep::load(&path).unwrap();
    let err = folder_readings(&sw, &tmp.path().join("out2"), None)
        .err()
        .expect("a reading without a job of its own is refused")
        .to_string();
    assert!(
        err.contains("reading `same` runs exactly the jobs"),
        "{err}"
    );
}
