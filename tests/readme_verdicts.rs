//! The README's verdict table is `nepso report --verdicts`'s: the block
//! between the README's two marker comments must equal the table that
//! `nepso::report::verdicts` computes from the committed results under
//! `results/`, with its links prefixed by `results/` so that they work from
//! the repository root (the command's own links are relative to the results
//! folder). A hand edit of the table fails here, and so does a changed
//! committed result that the README was not updated for.
//!
//! After a result changed on purpose, rewrite the block with
//! `NEPSO_BLESS=1 cargo test --release --test all readme_verdicts`.
#![cfg(feature = "cli")] // the experiments floor (ARCHITECTURE.md)

use nepso::report::verdicts::{verdicts, verdicts_markdown};
use std::path::PathBuf;

/// The marker comments around the table; the start marker is one whole line.
const START: &str = "<!-- verdicts: nepso report --verdicts, links from the repository root; tests/readme_verdicts.rs checks it -->\n";
const END: &str = "<!-- /verdicts -->";

/// The link prefix: the results folder as seen from README.md.
const LINK: &str = "results/";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn readme_verdicts_equal_the_command() {
    let readme_path = root().join("README.md");
    let readme = std::fs::read_to_string(&readme_path).unwrap();
    let v = verdicts(&root().join("results")).unwrap();
    assert!(!v.is_empty(), "no verdicts computed");
    let want = verdicts_markdown(&v, LINK);

    let start = readme
        .find(START)
        .unwrap_or_else(|| panic!("README.md has no line {START:?}"))
        + START.len();
    let end = start
        + readme[start..]
            .find(END)
            .unwrap_or_else(|| panic!("README.md has no {END:?} after the start marker"));
    let have = &readme[start..end];

    if have != want && std::env::var_os("NEPSO_BLESS").is_some() {
        let blessed = format!("{}{want}{}", &readme[..start], &readme[end..]);
        std::fs::write(&readme_path, blessed).unwrap();
        return;
    }
    if have != want {
        let (h, w): (Vec<&str>, Vec<&str>) = (have.lines().collect(), want.lines().collect());
        let diff: Vec<String> = (0..h.len().max(w.len()))
            .map(|i| {
                (
                    h.get(i).copied().unwrap_or(""),
                    w.get(i).copied().unwrap_or(""),
                )
            })
            .filter(|(h, w)| h != w)
            .map(|(h, w)| format!("  README:  {h}\n  command: {w}"))
            .collect();
        panic!(
            "README.md's verdict table is not `nepso report --verdicts`'s \
             ({} lines against {}); first differing lines:\n{}\n\
             rewrite it with NEPSO_BLESS=1 cargo test --release --test all readme_verdicts",
            h.len(),
            w.len(),
            diff.into_iter().take(3).collect::<Vec<_>>().join("\n")
        );
    }

    // Every link of the table reaches its file from the repository root.
    for x in &v {
        let p = root().join(LINK).join(&x.source);
        assert!(
            p.exists(),
            "the README links {}, which does not exist",
            p.display()
        );
    }
}
