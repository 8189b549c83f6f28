//! The repository's pages, as a reader meets them: no page cites an issue
//! number, and no relative link of the hand-written pages leads nowhere.
//!
//! * **No issue numbers.** An issue tracker is not part of the repository,
//!   so "issue 24" tells a reader nothing; a page names the study, the
//!   section or the commit instead. Every tracked `*.md`, every tracked
//!   `scenarios/**/*.toml` and every tracked source file (`*.rs`, `*.py`,
//!   `*.pyi`: their comments) is read, and the words "issue" or "issues"
//!   (any case, at a word's start) followed by optional blanks, `-`, `_` or
//!   `#` and then a digit fail, also across a line break and in a heading's
//!   anchor (`...-issue-33`). What is left out is listed in [`EXCLUDED`]
//!   and [`KEPT_LINES`], each with its reason.
//! * **Links that arrive.** Every relative Markdown link `](path)` or
//!   `](path#anchor)` (outside code) in `README.md`, `ARCHITECTURE.md`,
//!   `docs/**/*.md` and `results/README.md` must name a file or folder that exists, and an anchor
//!   into a `.md` file (or into the page itself, `](#anchor)`) must be the
//!   GitHub anchor of one of that file's headings: lowercase, spaces to
//!   `-`, punctuation dropped, `-1`, `-2`, ... for repeats.
//!
//! The same checks run on planted pages below, so each is seen to fail on
//! a citation and on a broken link or anchor.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Pages left out of the citation check, each with its reason.
const EXCLUDED: &[(&str, &str)] = &[
    (
        "results/REPORT.md",
        "written by `nepso report --page`; it quotes the scenarios' \
         `description` values, which are kept (see KEPT_LINES)",
    ),
    (
        "tests/docs_pages.rs",
        "this test: its planted pages cite issues on purpose",
    ),
];

/// Lines that still cite an issue, kept on purpose: (file, the whole line).
/// An entry that no longer matches a line fails, so the list shrinks when
/// a line is fixed.
const KEPT_LINES: &[(&str, &str)] = &[
    // A `description` is part of the scenario's content hash, which each
    // committed results folder stores (`scenario.hash`, checked by
    // tests/profiles.rs): changing it would orphan the committed results.
    (
        "scenarios/cpg-study/nepso-diagnosis.toml",
        "description = \"issue 24 diagnosis: NEPSO and PSO variant 3 under the paper-fit robot, Table 10 settings, the 20 seeds of block B, traced\"",
    ),
    (
        "scenarios/cpg-study/nepso-trace-base.toml",
        "description = \"issue 24: the robot NEPSO (base reading) traced, paper-fit robot, Table 10 settings, the 3 seeds of block A\"",
    ),
    (
        "scenarios/cpg-study/nepso-trace-leader.toml",
        "description = \"issue 24: the stage-1 leader (around_entries, fixed 0.1, e_best per particle, switch_eq17) traced, paper-fit robot, Table 10 settings, the 3 seeds of block A\"",
    ),
    (
        "scenarios/cpg-study/variant3-swarm50-block-a.toml",
        "description = \"issue 24, a control: PSO variant 3 with NEPSO's swarm of 50, paper-fit robot, Table 10 settings otherwise, the 3 seeds of block A\"",
    ),
    (
        "scenarios/cpg-study/variant3-swarm50-block-c.toml",
        "description = \"issue 24, a control: PSO variant 3 with NEPSO's swarm of 50, paper-fit robot, Table 10 settings otherwise, the 20 seeds of block C\"",
    ),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The tracked files that match a pathspec (`git ls-files`), relative to
/// the root, with `/` separators.
fn tracked(pathspec: &str) -> Vec<String> {
    let out = Command::new("git")
        .args(["ls-files", "-z", "--", pathspec])
        .current_dir(root())
        .output()
        .expect("git runs (the pages checked are the tracked ones)");
    assert!(
        out.status.success(),
        "git ls-files failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let files: Vec<String> = String::from_utf8(out.stdout)
        .expect("tracked paths are UTF-8")
        .split('\0')
        .filter(|p| !p.is_empty())
        .map(str::to_string)
        .collect();
    assert!(!files.is_empty(), "no tracked file matches {pathspec}");
    files
}

/// Where `text` cites an issue number: (line number, the line) for each.
fn issue_citations(text: &str) -> Vec<(usize, String)> {
    let lower = text.to_ascii_lowercase();
    let bytes = lower.as_bytes();
    let mut found = Vec::new();
    let mut from = 0;
    while let Some(at) = lower[from..].find("issue") {
        let start = from + at;
        from = start + "issue".len();
        if start > 0 && bytes[start - 1].is_ascii_alphanumeric() {
            continue; // "tissue"
        }
        let mut i = from;
        if bytes.get(i) == Some(&b's') {
            i += 1;
        }
        let mut hashes = 0;
        while let Some(&b) = bytes.get(i) {
            match b {
                b' ' | b'\t' | b'\r' | b'\n' | b'-' | b'_' => i += 1,
                b'#' if hashes == 0 => {
                    hashes += 1;
                    i += 1
                }
                _ => break,
            }
        }
        if bytes.get(i).is_some_and(u8::is_ascii_digit) {
            let line = text[..start].matches('\n').count() + 1;
            let line_text = text.lines().nth(line - 1).unwrap_or("").to_string();
            found.push((line, line_text));
        }
    }
    found
}

/// The text with the kept lines of `path` blanked (same line count), and
/// the kept entries of `path` that matched no line.
fn without_kept_lines(path: &str, text: &str) -> (String, Vec<&'static str>) {
    let kept: Vec<&'static str> = KEPT_LINES
        .iter()
        .filter(|(p, _)| *p == path)
        .map(|(_, l)| *l)
        .collect();
    let mut seen = BTreeSet::new();
    let lines: Vec<&str> = text
        .split('\n')
        .map(|l| {
            if kept.contains(&l) {
                seen.insert(l);
                ""
            } else {
                l
            }
        })
        .collect();
    let stale = kept.into_iter().filter(|l| !seen.contains(l)).collect();
    (lines.join("\n"), stale)
}

#[test]
fn no_page_cites_an_issue_number() {
    let mut files = tracked("*.md");
    files.extend(tracked("scenarios/*.toml"));
    // The code's comments and doc comments are read by newcomers too.
    for code in ["*.rs", "*.py", "*.pyi"] {
        files.extend(tracked(code));
    }
    let mut problems = Vec::new();
    for (path, _) in EXCLUDED {
        if !files.iter().any(|f| f == path) {
            problems.push(format!(
                "{path}: excluded but not tracked; drop it from EXCLUDED"
            ));
        }
    }
    let mut checked = 0;
    for path in &files {
        if EXCLUDED.iter().any(|(p, _)| p == path) {
            continue;
        }
        let text =
            std::fs::read_to_string(root().join(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
        let (text, stale) = without_kept_lines(path, &text);
        for line in stale {
            problems.push(format!(
                "{path}: KEPT_LINES names a line it no longer has: {line}"
            ));
        }
        for (n, line) in issue_citations(&text) {
            problems.push(format!(
                "{path}:{n}: cites an issue number: {}",
                line.trim()
            ));
        }
        checked += 1;
    }
    assert!(
        problems.is_empty(),
        "name the study, the section or the commit instead:\n{}",
        problems.join("\n")
    );
    eprintln!("{checked} pages, scenario and source files cite no issue number");
}

/// The text without fenced code blocks and inline code spans (replaced by
/// blanks, so line breaks stay where they were).
fn prose(text: &str) -> String {
    outside_fences(text)
        .split_inclusive('\n')
        .map(without_code_spans)
        .collect()
}

/// The text without fenced code blocks (each line of one left empty).
fn outside_fences(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut fence: Option<&str> = None;
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let marker = ["```", "~~~"].into_iter().find(|m| t.starts_with(m));
        match (fence, marker) {
            (None, None) => out.push_str(line),
            (None, Some(m)) => fence = Some(m),
            (Some(f), Some(m)) if f == m => fence = None,
            (Some(_), _) => {}
        }
        if fence.is_some() || marker.is_some() {
            out.push('\n');
        }
    }
    out
}

/// A line without its inline code spans (each replaced by a blank): a run
/// of backticks up to the next run of the same length.
fn without_code_spans(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(open) = rest.find('`') {
        let ticks = rest[open..].bytes().take_while(|&b| b == b'`').count();
        let run = "`".repeat(ticks);
        let after = &rest[open + ticks..];
        let close = after.char_indices().map(|(i, _)| i).find(|&i| {
            after[i..].starts_with(&run)
                && !after[i + ticks..].starts_with('`')
                && (i == 0 || after.as_bytes()[i - 1] != b'`')
        });
        let Some(c) = close else { break };
        out.push_str(&rest[..open]);
        out.push(' ');
        rest = &after[c + ticks..];
    }
    out.push_str(rest);
    out
}

/// The GitHub anchor of a heading's text.
fn slug(heading: &str) -> String {
    // A link in a heading shows its text: [text](url) -> text.
    let mut text = String::new();
    let mut rest = heading;
    while let Some(open) = rest.find('[') {
        let Some(mid) = rest[open..].find("](") else {
            break;
        };
        let Some(close) = rest[open + mid..].find(')') else {
            break;
        };
        text.push_str(&rest[..open]);
        text.push_str(&rest[open + 1..open + mid]);
        rest = &rest[open + mid + close + 1..];
    }
    text.push_str(rest);
    let mut out = String::new();
    for c in text.trim().chars().flat_map(char::to_lowercase) {
        if c.is_alphanumeric() || c == '-' || c == '_' {
            out.push(c);
        } else if c == ' ' {
            out.push('-');
        }
    }
    out
}

/// Every anchor a Markdown page has: its headings' GitHub anchors (repeats
/// numbered) and any `<a id=...>` / `<a name=...>`.
fn anchors(text: &str) -> BTreeSet<String> {
    let mut all = BTreeSet::new();
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    // A heading's code spans are part of its text (their backticks drop).
    for line in outside_fences(text).lines() {
        let hashes = line.bytes().take_while(|&b| b == b'#').count();
        if (1..=6).contains(&hashes) && line[hashes..].starts_with(' ') {
            let title = line[hashes..].trim().trim_end_matches('#').trim_end();
            let base = slug(title);
            let n = counts.entry(base.clone()).or_insert(0);
            all.insert(if *n == 0 {
                base.clone()
            } else {
                format!("{base}-{n}")
            });
            *n += 1;
        }
    }
    // Raw HTML anchors, outside code.
    let prose = prose(text);
    for key in ["<a id=\"", "<a name=\""] {
        for (at, _) in prose.match_indices(key) {
            let rest = &prose[at + key.len()..];
            if let Some(end) = rest.find('"') {
                all.insert(rest[..end].to_string());
            }
        }
    }
    all
}

/// `%20` and the like, decoded.
fn percent_decoded(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = s
            .get(i + 1..i + 3)
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        if let (b'%', Some(v)) = (b[i], hex) {
            out.push(v);
            i += 3;
            continue;
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The relative links of a page: (line number, target) for each `](...)`
/// outside code, web and mail links left out.
fn relative_links(text: &str) -> Vec<(usize, String)> {
    let prose = prose(text);
    let mut links = Vec::new();
    for (at, _) in prose.match_indices("](") {
        let rest = &prose[at + 2..];
        // The target ends at the `)` that closes it (one level of nested
        // parentheses allowed), or at a blank before a title.
        let mut depth = 0;
        let mut end = None;
        for (i, c) in rest.char_indices() {
            match c {
                '(' => depth += 1,
                ')' if depth == 0 => {
                    end = Some(i);
                    break;
                }
                ')' => depth -= 1,
                '\n' => break,
                _ => {}
            }
        }
        let Some(end) = end else { continue };
        let target = rest[..end].split_whitespace().next().unwrap_or("");
        let target = target.trim_start_matches('<').trim_end_matches('>');
        if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
            continue;
        }
        let line = prose[..at].matches('\n').count() + 1;
        links.push((line, target.to_string()));
    }
    links
}

/// What is wrong with the relative links of `page` (a path under `root`).
fn broken_links(root: &Path, page: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root.join(page)).unwrap_or_else(|e| panic!("{page}: {e}"));
    let dir = Path::new(page).parent().unwrap_or(Path::new(""));
    let mut problems = Vec::new();
    for (line, target) in relative_links(&text) {
        let (path, anchor) = match target.split_once('#') {
            Some((p, a)) => (p, Some(a)),
            None => (target.as_str(), None),
        };
        let path = percent_decoded(path);
        let file = if path.is_empty() {
            PathBuf::from(page)
        } else if let Some(from_root) = path.strip_prefix('/') {
            PathBuf::from(from_root)
        } else {
            dir.join(&path)
        };
        let on_disk = root.join(&file);
        if !on_disk.exists() {
            problems.push(format!("{page}:{line}: ]({target}): no {}", file.display()));
            continue;
        }
        let Some(anchor) = anchor else { continue };
        if on_disk.extension().and_then(|e| e.to_str()) != Some("md") {
            continue; // an anchor into source text (#L10) is GitHub's, not a heading
        }
        let target_text = std::fs::read_to_string(&on_disk).unwrap();
        if !anchors(&target_text).contains(&percent_decoded(anchor)) {
            problems.push(format!(
                "{page}:{line}: ]({target}): {} has no heading with the anchor #{anchor}",
                file.display()
            ));
        }
    }
    problems
}

/// The pages whose links are checked: the README, ARCHITECTURE.md, docs/
/// and results/README.md (the hand-written pages; the other pages under
/// results/ are written by commands).
fn linked_pages() -> Vec<String> {
    tracked("*.md")
        .into_iter()
        .filter(|p| {
            p == "README.md"
                || p == "ARCHITECTURE.md"
                || p == "results/README.md"
                || p.starts_with("docs/")
        })
        .collect()
}

#[test]
fn relative_links_reach_their_file_and_heading() {
    let pages = linked_pages();
    assert!(pages.iter().any(|p| p == "README.md"), "{pages:?}");
    let mut problems = Vec::new();
    let mut links = 0;
    for page in &pages {
        links += relative_links(&std::fs::read_to_string(root().join(page)).unwrap()).len();
        problems.extend(broken_links(&root(), page));
    }
    assert!(
        problems.is_empty(),
        "broken links:\n{}",
        problems.join("\n")
    );
    eprintln!(
        "{links} relative links in {} pages reach their file and heading",
        pages.len()
    );
}

#[test]
fn the_checks_catch_planted_violations() {
    // Citations, in the forms the pages had.
    for text in [
        "as issue 24 found",
        "the Table 11 score of Issue 14.",
        "(issues 9 and 14)",
        "see issue #16",
        "reading under which it passed (issue\n  14; the paper-fit robot)",
        "[its section](docs/performance.md#the-search-2026-12-24-issue-33)",
    ] {
        assert_eq!(issue_citations(text).len(), 1, "{text:?}");
    }
    assert_eq!(issue_citations("a\nb (issue 9)\n")[0].0, 2);
    for text in [
        "the issue asks for 40",
        "tissue 3",
        "issues: 2 of them",
        "the issue's #",
    ] {
        assert!(issue_citations(text).is_empty(), "{text:?}");
    }
    let kept = KEPT_LINES[0];
    let (text, stale) = without_kept_lines(kept.0, &format!("a\n{}\nb", kept.1));
    assert!(issue_citations(&text).is_empty() && stale.is_empty());
    assert_eq!(without_kept_lines(kept.0, "a\nb").1, [kept.1]);

    // Anchors as GitHub writes them.
    let page = "# Title\n\n## The search against ODE's own step (2026-12-24)\n\
                ## The README's speed and CI tables in full (2026-12-24)\n\
                ## Tables 6–9 under `paper-fit`\n## Repeat\n## Repeat\n\
                ```\n# not a heading\n```\n";
    let a = anchors(page);
    for want in [
        "title",
        "the-search-against-odes-own-step-2026-12-24",
        "the-readmes-speed-and-ci-tables-in-full-2026-12-24",
        "tables-69-under-paper-fit",
        "repeat",
        "repeat-1",
    ] {
        assert!(a.contains(want), "{want} not in {a:?}");
    }
    assert!(!a.contains("not-a-heading"), "{a:?}");

    // Links: a planted tree with one good and four broken ones.
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(tmp.path().join("docs")).unwrap();
    std::fs::write(tmp.path().join("docs/page.md"), page).unwrap();
    std::fs::write(
        tmp.path().join("README.md"),
        "[ok](docs/page.md#repeat-1) [ok](#top) [web](https://example.org/x#y)\n\
         `[code](nowhere.md)`\n\
         [gone](docs/missing.md) [bad anchor](docs/page.md#the-search-against-odes-own-step-2026-12-24-issue-33)\n\
         [self](#nowhere) [dir](docs/) [up](../outside.md)\n\n# Top\n",
    )
    .unwrap();
    let problems = broken_links(tmp.path(), "README.md");
    assert_eq!(problems.len(), 4, "{problems:#?}");
    assert!(problems[0].contains("docs/missing.md"), "{problems:#?}");
    assert!(problems[1].contains("#the-search-against-odes-own-step-2026-12-24-issue-33"));
    assert!(problems[2].contains("#nowhere"), "{problems:#?}");
    assert!(problems[3].contains("../outside.md"), "{problems:#?}");
}
