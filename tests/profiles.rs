//! The literal and paper-fit profiles (`scenarios/literal/`,
//! `scenarios/paper-fit/` and their quick copies) are readings of the
//! numerical sweep: each file names its sweep and reading in its header,
//! and must run exactly what that reading runs on the confirmation block
//! (same problem, interpretation, methods, seed, seeding; the quick copies
//! with fewer runs). A hand edit of a profile that drifts from the study
//! fails here.

use nepso::experiment::sweep::Sweep;
use nepso::experiment::LoadedScenario;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn header(text: &str, key: &str) -> String {
    text.lines()
        .find_map(|l| l.strip_prefix(&format!("# {key}: ")))
        .unwrap_or_else(|| panic!("no `# {key}:` header"))
        .trim()
        .to_string()
}

fn check_folder(dir: &Path) {
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        n += 1;
        let profile = LoadedScenario::load(&path).unwrap();
        let sweep = root().join(header(&profile.text, "sweep"));
        let reading = header(&profile.text, "reading");
        let p = &profile.scenario;
        let sw =
            Sweep::load_with(&sweep, Some(p.experiment.seed), Some(p.experiment.runs)).unwrap();
        let r = sw
            .readings()
            .unwrap()
            .into_iter()
            .find(|r| r.name == reading)
            .unwrap_or_else(|| panic!("{}: no reading `{reading}`", path.display()));
        let b = sw
            .bases
            .iter()
            .position(|b| b.path.file_name() == path.file_name())
            .unwrap_or_else(|| panic!("{}: no base of that name", path.display()));
        let want = sw.instantiate(&r, b).unwrap().scenario;
        let here = path.display();
        assert_eq!(p.problem, want.problem, "{here}: problem");
        assert_eq!(
            p.interpretation, want.interpretation,
            "{here}: interpretation"
        );
        assert_eq!(p.experiment.seed, want.experiment.seed, "{here}: seed");
        assert_eq!(
            p.experiment.seeding, want.experiment.seeding,
            "{here}: seeding"
        );
        // The profile may add context rows (CMA-ES, random search).
        for m in &want.methods {
            assert!(
                p.methods.contains(m),
                "{here}: method `{}` differs from the reading's",
                m.name
            );
        }
    }
    assert_eq!(n, 4, "{}: four table profiles", dir.display());
}

#[test]
fn profiles_are_the_readings_they_name() {
    for d in [
        "scenarios/literal",
        "scenarios/paper-fit",
        "scenarios/quick/literal",
        "scenarios/quick/paper-fit",
    ] {
        check_folder(&root().join(d));
    }
}
