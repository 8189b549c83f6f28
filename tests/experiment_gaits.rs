//! `nepso gaits DIR` writes `DIR/gaits/` again from `best-params.csv`: the
//! bytes `nepso run` wrote there (a tiny search run, its gaits deleted and
//! rebuilt), and the bytes of a trajectory that was committed before the
//! trajectories left the repository (pinned by length and FNV-1a hash).
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use crate::support::bin::ok;
use crate::support::tiny::BIPED;
use std::collections::BTreeMap;
use std::path::Path;

/// Every file of `dir` by name, with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_str().unwrap().to_string();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[test]
fn gaits_rebuilds_what_run_wrote() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = tmp.path().join("tiny.toml");
    std::fs::write(&scenario, BIPED).unwrap();
    let out = tmp.path().join("out");
    let (sc, o) = (scenario.to_str().unwrap(), out.to_str().unwrap());
    ok(&["run", sc, "--out", o, "--quiet", "--threads", "1"]);
    let gaits = out.join("gaits");
    let ran = files(&gaits);
    for stem in ["pso-variant-3", "nepso"] {
        for suffix in ["-trajectory.csv", "-gait.svg", "-gait.png"] {
            assert!(ran.contains_key(&format!("{stem}{suffix}")), "{ran:?}");
        }
    }
    assert_eq!(ran.len(), 6, "{:?}", ran.keys());

    std::fs::remove_dir_all(&gaits).unwrap();
    let printed = ok(&["gaits", o]);
    assert!(printed.contains(": 2 gaits in "), "{printed}");
    let rebuilt = files(&gaits);
    assert_eq!(
        rebuilt.keys().collect::<Vec<_>>(),
        ran.keys().collect::<Vec<_>>()
    );
    for (name, bytes) in &ran {
        assert!(rebuilt[name] == *bytes, "{name} differs from run's");
    }
}

#[test]
fn gaits_rebuilds_a_committed_trajectory() {
    // The smallest committed search with a 10 s gait: one method (NEPSO).
    let run = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results/cpg-study/paper-fit-nepso-100-generations");
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    std::fs::create_dir(&dir).unwrap();
    for f in ["scenario.toml", "best-params.csv"] {
        std::fs::copy(run.join(f), dir.join(f)).unwrap();
    }
    ok(&["gaits", dir.to_str().unwrap()]);
    let csv = std::fs::read(dir.join("gaits/nepso-trajectory.csv")).unwrap();
    // `git show 780042a:results/cpg-study/paper-fit-nepso-100-generations/gaits/nepso-trajectory.csv`
    assert_eq!(
        (csv.len(), fnv1a(&csv)),
        (960_028, 0x240a_7cf1_8b54_2c22),
        "the rebuilt trajectory differs from the one committed"
    );
    // The committed pictures are drawn from it.
    for ext in ["svg", "png"] {
        let name = format!("gaits/nepso-gait.{ext}");
        assert!(
            std::fs::read(dir.join(&name)).unwrap() == std::fs::read(run.join(&name)).unwrap(),
            "{name} differs from the committed one"
        );
    }
}
