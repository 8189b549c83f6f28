//! Each file format has one owner module, and the owner reads back every
//! committed file of its format to the same bytes: so a refactor of a
//! reader or a writer that changed an output bit fails here, and a reader
//! that the owner does not understand is a damaged file, named.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::experiment::best_params::{self, BestParams};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every file named `name` under `results/` in a `nepso` results folder
/// (one that holds a `scenario.toml`; others, such as pycma's, write their
/// own formats).
fn committed(name: &str) -> Vec<PathBuf> {
    fn walk(dir: &Path, name: &str, out: &mut Vec<PathBuf>) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, name, out);
            } else if p.file_name().is_some_and(|f| f == name)
                && dir.join("scenario.toml").is_file()
            {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&root().join("results"), name, &mut out);
    out.sort();
    out
}

#[test]
fn every_committed_best_params_file_reads_back_to_its_bytes() {
    let files = committed(best_params::FILE);
    assert!(files.len() > 100, "only {} files", files.len());
    let mut robust = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let b = BestParams::read(f).unwrap_or_else(|e| panic!("{e:#}"));
        robust += usize::from(b.robust_names.is_some());
        assert_eq!(b.to_csv(), text, "{}", f.display());
    }
    assert!(robust > 0, "no committed file with robustness columns");
}
