//! The literal and paper-fit profiles are readings of the numerical sweep.
//!
//! * `nepso::optim::Profile`, the one place their contents live, must be
//!   the reading the study confirmed: paper-fit the rank-1 reading of
//!   `results/study/confirmation/readings.csv`, literal its `base`.
//! * The scenario files (`scenarios/literal/`, `scenarios/paper-fit/` and
//!   their quick copies) name their profile in one line and their sweep
//!   and reading in their header, and must run exactly what that reading
//!   runs on the confirmation block (same problem, interpretation,
//!   methods, seed, seeding; the quick copies with fewer runs).
//! * `profile` is a field of `[interpretation]` and a sweep axis; the
//!   fields set beside it override it.
//! * Every scenario with committed results still hashes to the
//!   `scenario.hash` of its results folder.
//!
//! A hand edit of a profile that drifts from the study fails here.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::LoadedScenario;
use nepso::optim::options::{BoundHandling, UpdateOrder};
use nepso::optim::{Algorithm, Profile};
use nepso::study::sweep::Sweep;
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

fn check_folder(dir: &Path, profiles: usize) {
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
    assert_eq!(n, profiles, "{}: profiles", dir.display());
}

#[test]
fn profiles_are_the_readings_they_name() {
    // Four table profiles each; the paper-fit folders also hold the
    // paper-fit robot's Table 10 search (the quick one with
    // T_pre 3 s and 2 runs).
    for (d, n) in [
        ("scenarios/literal", 4),
        ("scenarios/paper-fit", 5),
        ("scenarios/quick/literal", 4),
        ("scenarios/quick/paper-fit", 5),
    ] {
        check_folder(&root().join(d), n);
    }
}

/// Every scenario file under `dir`, recursively.
fn scenario_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.is_dir() {
            scenario_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "toml") {
            out.push(path);
        }
    }
}

/// The committed results were made from the scenario files as they were
/// then; a scenario file may change its wording (a profile in one line,
/// parameters left to Table 5's defaults) but not what it runs: its
/// content hash must still be the `scenario.hash` of its results folder.
#[test]
fn committed_results_still_match_their_scenarios() {
    let mut files = Vec::new();
    scenario_files(&root().join("scenarios"), &mut files);
    let mut checked = 0;
    let frozen = root().join("scenarios/cpg-study/bases");
    for path in files {
        if path.starts_with(&frozen) {
            // A frozen base keeps the name (and so the hash) of the scenario
            // it was copied from, whose results have moved on; the sweeps
            // built on it are checked by the test below.
            continue;
        }
        let Ok(s) = LoadedScenario::load(&path) else {
            continue; // a sweep file or a parameter file
        };
        let stored = root()
            .join("results")
            .join(&s.scenario.experiment.name)
            .join("scenario.hash");
        let Ok(hash) = std::fs::read_to_string(&stored) else {
            continue; // no committed results (e.g. the quick scenarios)
        };
        assert_eq!(
            s.content_hash(),
            hash.trim(),
            "{}: its content changed since {} was made",
            path.display(),
            stored.display()
        );
        checked += 1;
    }
    eprintln!("{checked} scenarios match their committed results");
    // The four tables, both profiles, and the biped searches.
    assert!(
        checked >= 16,
        "only {checked} scenarios have committed results"
    );
}

/// Every committed folder sweep (`folders = true` under scenarios/cpg-study/)
/// still expands to the readings its folders hold: each reading's content
/// hash is its folder's `scenario.hash`, and every slice is finished. A
/// change to a base that a committed sweep runs on (the paper-fit robot's
/// adoption, say) fails here unless the sweep points at a frozen copy.
#[test]
fn committed_folder_sweeps_still_find_their_records() {
    use nepso::study::sweep::{estimate, folder_readings};
    let mut sweeps = 0;
    for e in std::fs::read_dir(root().join("scenarios/cpg-study")).unwrap() {
        let path = e.unwrap().path();
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        if path.extension().is_none_or(|x| x != "toml") || !text.contains("\nfolders = true") {
            continue;
        }
        let sw = Sweep::load(&path).unwrap();
        let out = root().join(sw.default_out());
        if !out.join("readings").is_dir() {
            continue; // not run, or its records are not committed
        }
        let readings = folder_readings(&sw, &out, None).unwrap();
        for r in &readings {
            let stored = std::fs::read_to_string(r.dir.join("scenario.hash"))
                .unwrap_or_else(|e| panic!("{}: {e}", r.dir.display()));
            assert_eq!(r.exp.hash, stored.trim(), "{}", r.dir.display());
        }
        let est = estimate(&readings).unwrap();
        assert_eq!(est.finished, est.total, "{}", path.display());
        sweeps += 1;
    }
    // nepso-readings, nepso-confirm and adoption at least.
    assert!(sweeps >= 3, "only {sweeps} committed folder sweeps");
}

/// The reading of the numerical study at `rank` in the confirmation's
/// readings.csv (the block the profiles were confirmed on).
fn confirmed_reading(rank: usize) -> String {
    let path = root().join("results/study/confirmation/readings.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    let head = rows.headers().unwrap().clone();
    let (r, n) = (
        head.iter().position(|h| h == "rank").unwrap(),
        head.iter().position(|h| h == "reading").unwrap(),
    );
    rows.records()
        .map(|row| row.unwrap())
        .find(|row| row[r] == rank.to_string())
        .map(|row| row[n].to_string())
        .unwrap_or_else(|| panic!("{}: no rank {rank}", path.display()))
}

#[test]
fn each_profile_is_the_reading_the_study_confirmed() {
    let sweep = Sweep::load(&root().join("scenarios/study/numerical.toml")).unwrap();
    let readings = sweep.readings().unwrap();
    for (profile, name) in [
        (Profile::PaperFit, confirmed_reading(1)),
        (Profile::Literal, "base".to_string()),
    ] {
        let r = readings.iter().find(|r| r.name == name).unwrap();
        for b in 0..sweep.bases.len() {
            let s = sweep.instantiate(r, b).unwrap().scenario;
            assert_eq!(s.interpretation, profile.options(), "{profile}, {name}");
            let v1 = s
                .methods
                .iter()
                .find(|m| m.algorithm == Algorithm::Variant1)
                .unwrap();
            assert_eq!(v1.alpha, Some(profile.variant1_alpha()), "{profile}");
        }
    }
}

const SMALL: &str = "[experiment]\nname = \"p\"\nseed = 1\nruns = 1\n\n[problem]\nkind = \"function\"\nfunction = \"sphere\"\ndimension = 2\n\n[[methods]]\nname = \"V1\"\nalgorithm = \"variant1\"\n\n[[methods]]\nname = \"N\"\nalgorithm = \"nepso\"\nswarm = 4\n";

fn parse(interpretation: &str) -> nepso::experiment::Scenario {
    let text = format!("{SMALL}\n[interpretation]\n{interpretation}\n");
    LoadedScenario::from_text(Path::new("p.toml"), text)
        .unwrap()
        .scenario
}

#[test]
fn a_profile_expands_and_the_fields_beside_it_override_it() {
    // No profile: literal, and Table 5 for every parameter left out.
    let s = parse("");
    assert_eq!(s.interpretation, Profile::Literal.options());
    let (v1, n) = (&s.methods[0], &s.methods[1]);
    assert_eq!((v1.swarm, v1.generations), (30, 50));
    assert_eq!((v1.c1, v1.c2, v1.alpha), (Some(1.7), Some(1.7), Some(1.66)));
    assert_eq!((n.swarm, n.k, n.m), (4, Some(10), Some(300)));
    // The paper-fit profile, alpha included.
    let s = parse("profile = \"paper-fit\"");
    assert_eq!(s.interpretation, Profile::PaperFit.options());
    assert_eq!(s.methods[0].alpha, Some(0.66));
    // A field beside the profile wins; the others stay the profile's.
    let s = parse("profile = \"paper-fit\"\nbounds = \"clip\"");
    assert_eq!(s.interpretation.bounds, BoundHandling::Clip);
    assert_eq!(s.interpretation.update, UpdateOrder::Asynchronous);
    // Spelled out or named, the same content hash.
    let named = LoadedScenario::from_text(
        Path::new("p.toml"),
        format!("{SMALL}\n[interpretation]\nprofile = \"paper-fit\"\n"),
    )
    .unwrap();
    let spelled = LoadedScenario::from_text(
        Path::new("p.toml"),
        format!(
            "{}\n[interpretation]\n{}",
            SMALL.replace(
                "algorithm = \"variant1\"\n",
                "algorithm = \"variant1\"\nswarm = 30\ngenerations = 50\nc1 = 1.7\nc2 = 1.7\nalpha = 0.66\n"
            ),
            toml::to_string(&Profile::PaperFit.options()).unwrap()
        ),
    )
    .unwrap();
    assert_eq!(named.scenario, spelled.scenario);
    assert_eq!(named.content_hash(), spelled.content_hash());
    // An unknown profile is an error at its line.
    let e = LoadedScenario::from_text(
        Path::new("p.toml"),
        format!("{SMALL}\n[interpretation]\nprofile = \"paper_fit\"\n"),
    )
    .unwrap_err();
    assert_eq!(e.field, "interpretation.profile", "{e}");
    assert!(e.message.contains("paper-fit"), "{e}");
}

#[test]
fn the_profile_is_a_sweep_axis() {
    let text = format!(
        "[sweep]\n[sweep.axes]\n\"interpretation.profile\" = [\"literal\", \"paper-fit\"]\n{SMALL}"
    );
    let sweep = Sweep::from_text(Path::new("s.toml"), &text).unwrap();
    let r = sweep.readings().unwrap();
    let names: Vec<&str> = r.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["base", "profile=literal", "profile=paper-fit"]);
    for (reading, profile) in [(&r[1], Profile::Literal), (&r[2], Profile::PaperFit)] {
        let s = sweep.instantiate(reading, 0).unwrap().scenario;
        assert_eq!(s.interpretation, profile.options());
        assert_eq!(s.methods[0].alpha, Some(profile.variant1_alpha()));
    }
}

/// Every results folder (those of sweeps included) keeps the scenario text
/// it was run from: parsed by today's code it must still give the stored
/// hash, or a resume or merge of that folder would refuse it (and a changed
/// parse would mean the committed numbers no longer describe the file).
#[test]
fn every_results_folder_parses_to_its_stored_hash() {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.file_name().is_some_and(|n| n == "scenario.hash") {
                out.push(p);
            }
        }
    }
    let mut hashes = Vec::new();
    walk(&root().join("results"), &mut hashes);
    assert!(hashes.len() > 20, "{}", hashes.len());
    for h in hashes {
        let dir = h.parent().unwrap();
        let text = std::fs::read_to_string(dir.join("scenario.toml")).unwrap();
        let s = LoadedScenario::from_text(&dir.join("scenario.toml"), text).unwrap();
        assert_eq!(
            s.content_hash(),
            std::fs::read_to_string(&h).unwrap().trim(),
            "{}",
            dir.display()
        );
    }
}
