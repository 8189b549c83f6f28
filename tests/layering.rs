//! The house rule of ARCHITECTURE.md, as a test: a module imports only
//! from modules at its own place in the order of the floors or below it
//! (nothing imports upwards), and no two files import each other, not even
//! through a longer circle.
//!
//! It reads `src/` as text, as a reader would: every `use crate::…` and
//! `use super::…` (braces expanded) and every `crate::a::b` path outside
//! comments and outside the `#[cfg(test)] mod tests` at a file's end, each
//! resolved to the file of the longest module prefix it names. A name that
//! a `mod.rs` re-exports counts against that `mod.rs`; a file's use of its
//! own folder's `mod.rs` is not an edge (a child may name what its parent
//! re-exports). The solvers' `InnerState` dispatch needs no exception: each
//! solver's state is data in its own `state.rs` (ARCHITECTURE.md).
//!
//! The same checks run on planted trees below, so the test is seen to
//! fail on an upward import and on a circle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every top-level module of the crate and its place: a module may import
/// from a module of the same place or a lower one. Floors (ARCHITECTURE.md):
/// 0–2 the optimiser, 3–4 the robot, 5–10 the experiments.
const ORDER: &[(&str, u8)] = &[
    ("seed", 0),
    ("simd", 0),
    ("stats", 0),
    ("optim", 1),
    ("functions", 2),
    ("ode", 3),
    ("sandbox", 3),
    ("cpg", 3),
    ("biped", 4),
    ("plot", 5),
    ("experiment", 6),
    ("study", 7),
    ("report", 8),
    ("cli", 9),
    ("main", 10),
];

/// A source tree: each file's module path (`["optim", "swarm", "state"]`;
/// `lib.rs` is `[]`, `main.rs` is `["main"]`).
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(src, &mut files);
    files
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(src).unwrap().with_extension("");
            let mut parts: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            match parts.last().map(String::as_str) {
                Some("mod") | Some("lib") => {
                    parts.pop();
                }
                _ => {}
            }
            (parts, p)
        })
        .collect()
}

/// `text` without comments and without the test module at its end.
fn code(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let l = match line.find("//") {
            // A `//` inside a string is rare in this tree's imports; a
            // line that is cut there loses no `use`.
            Some(i) => &line[..i],
            None => line,
        };
        out.push_str(l);
        out.push('\n');
    }
    let mut cut = out.len();
    let mut from = 0;
    while let Some(i) = out[from..].find("#[cfg(test)]") {
        let at = from + i;
        let rest = out[at + "#[cfg(test)]".len()..].trim_start();
        if rest.starts_with("mod tests") {
            cut = at;
            break;
        }
        from = at + 1;
    }
    out.truncate(cut);
    out
}

/// Expand a `use` body (`a::{b, c::{d, e}}`) into its paths.
fn expand(prefix: &[String], body: &str, out: &mut Vec<Vec<String>>) {
    let body = body.trim();
    if let Some(open) = body.find('{') {
        let head: Vec<String> = body[..open]
            .split("::")
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        let inner = &body[open + 1..body.rfind('}').unwrap_or(body.len())];
        let mut pre = prefix.to_vec();
        pre.extend(head);
        let (mut depth, mut cur) = (0, String::new());
        for ch in inner.chars() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            if ch == ',' && depth == 0 {
                expand(&pre, &cur, out);
                cur.clear();
            } else {
                cur.push(ch);
            }
        }
        if !cur.trim().is_empty() {
            expand(&pre, &cur, out);
        }
    } else {
        let mut p = prefix.to_vec();
        let body = body.split(" as ").next().unwrap_or(body);
        p.extend(
            body.split("::")
                .map(str::trim)
                .filter(|s| !s.is_empty() && *s != "self" && *s != "*")
                .map(String::from),
        );
        out.push(p);
    }
}

/// The paths `text` (of the file of module `here`) imports, made absolute.
fn paths(here: &[String], text: &str) -> Vec<Vec<String>> {
    let text = code(text);
    // `super` of module `a::b` is `a`, whether `b` is `a/b.rs` or
    // `a/b/mod.rs`.
    let base = |supers: usize| -> Vec<String> {
        let mut m = here.to_vec();
        for _ in 0..supers {
            m.pop();
        }
        m
    };
    let absolute = |raw: &str| -> Option<Vec<String>> {
        let mut segs: Vec<&str> = raw.split("::").map(str::trim).collect();
        let mut out = match segs.first() {
            Some(&"crate") => {
                segs.remove(0);
                Vec::new()
            }
            Some(&"super") => {
                let n = segs.iter().take_while(|s| **s == "super").count();
                segs.drain(..n);
                base(n)
            }
            _ => return None,
        };
        out.extend(segs.into_iter().filter(|s| !s.is_empty()).map(String::from));
        Some(out)
    };
    let mut out = Vec::new();
    // `use` items, braces and all.
    let mut rest = text.as_str();
    while let Some(i) = rest.find("use ") {
        let before = rest[..i].chars().last();
        let tail = &rest[i + 4..];
        rest = tail;
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let t = tail.trim_start();
        if !(t.starts_with("crate::") || t.starts_with("super::")) {
            continue;
        }
        let Some(end) = t.find(';') else { continue };
        let body: String = t[..end].chars().filter(|c| !c.is_whitespace()).collect();
        let (kind, body) = body.split_once("::").unwrap();
        let mut expanded = Vec::new();
        expand(&[kind.to_string()], body, &mut expanded);
        for p in expanded {
            if let Some(a) = absolute(&p.join("::")) {
                out.push(a);
            }
        }
    }
    // Inline paths: `crate::a::b::c(...)`, `super::x::Y`.
    let bytes = text.as_bytes();
    for kw in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(i) = text[from..].find(kw) {
            let at = from + i;
            from = at + kw.len();
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
                continue;
            }
            let end = text[at..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(text.len(), |e| at + e);
            if let Some(a) = absolute(text[at..end].trim_end_matches(':')) {
                out.push(a);
            }
        }
    }
    out
}

/// The file of the longest module prefix of `path`.
fn resolve<'a>(mods: &'a BTreeMap<Vec<String>, PathBuf>, path: &[String]) -> Option<&'a PathBuf> {
    (0..=path.len()).rev().find_map(|n| mods.get(&path[..n]))
}

/// file -> the files it imports.
fn graph(src: &Path) -> BTreeMap<PathBuf, BTreeSet<PathBuf>> {
    let mods = modules(src);
    let mut g: BTreeMap<PathBuf, BTreeSet<PathBuf>> = BTreeMap::new();
    for (m, f) in &mods {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let edges = g.entry(f.clone()).or_default();
        if name == "lib.rs" || name == "main.rs" {
            // The roots declare the modules; they import nothing upwards.
            continue;
        }
        let text = std::fs::read_to_string(f).unwrap();
        for p in paths(m, &text) {
            let Some(t) = resolve(&mods, &p) else {
                continue;
            };
            let own_parent =
                t.file_name().is_some_and(|n| n == "mod.rs") && t.parent() == f.parent();
            if t != f && !own_parent && t.file_name().is_some_and(|n| n != "lib.rs") {
                edges.insert(t.clone());
            }
        }
    }
    g
}

/// The top-level module of a file under `src`.
fn top(src: &Path, f: &Path) -> String {
    let rel = f.strip_prefix(src).unwrap();
    let first = rel
        .components()
        .next()
        .unwrap()
        .as_os_str()
        .to_string_lossy();
    first.trim_end_matches(".rs").to_string()
}

/// Every import that runs up the order, as "a.rs -> b.rs (x above y)".
fn upward(src: &Path) -> Vec<String> {
    let place = |m: &str| ORDER.iter().find(|(n, _)| *n == m).map(|p| p.1);
    let mut bad = Vec::new();
    for (f, ts) in graph(src) {
        let from = top(src, &f);
        if from == "lib" {
            continue;
        }
        let Some(pf) = place(&from) else {
            bad.push(format!(
                "{}: module `{from}` has no place in ORDER",
                f.display()
            ));
            continue;
        };
        for t in ts {
            let to = top(src, &t);
            match place(&to) {
                Some(pt) if pt > pf => bad.push(format!(
                    "{} -> {} (`{from}` imports `{to}`, which is above it)",
                    f.strip_prefix(src).unwrap().display(),
                    t.strip_prefix(src).unwrap().display()
                )),
                Some(_) => {}
                None => bad.push(format!(
                    "{}: module `{to}` has no place in ORDER",
                    t.display()
                )),
            }
        }
    }
    bad
}

/// The groups of files that import each other (Tarjan's strongly connected
/// components of more than one file).
fn circles(src: &Path) -> Vec<Vec<String>> {
    let g = graph(src);
    let nodes: Vec<&PathBuf> = g.keys().collect();
    let idx: BTreeMap<&PathBuf, usize> = nodes.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let adj: Vec<Vec<usize>> = nodes
        .iter()
        .map(|n| g[*n].iter().filter_map(|t| idx.get(t).copied()).collect())
        .collect();
    struct T {
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(v: usize, adj: &[Vec<usize>], t: &mut T) {
        t.index[v] = Some(t.next);
        t.low[v] = t.next;
        t.next += 1;
        t.stack.push(v);
        t.on[v] = true;
        for &w in &adj[v] {
            match t.index[w] {
                None => {
                    visit(w, adj, t);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                _ => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                t.out.push(comp);
            }
        }
    }
    let n = nodes.len();
    let mut t = T {
        index: vec![None; n],
        low: vec![0; n],
        on: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if t.index[v].is_none() {
            visit(v, &adj, &mut t);
        }
    }
    t.out
        .into_iter()
        .map(|c| {
            let mut names: Vec<String> = c
                .into_iter()
                .map(|i| nodes[i].strip_prefix(src).unwrap().display().to_string())
                .collect();
            names.sort();
            names
        })
        .collect()
}

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn nothing_imports_upwards() {
    let bad = upward(&src());
    assert!(
        bad.is_empty(),
        "imports that run up the floors:\n{}",
        bad.join("\n")
    );
}

#[test]
fn no_two_files_import_each_other() {
    let c = circles(&src());
    assert!(c.is_empty(), "files that import each other: {c:?}");
}

#[test]
fn every_top_level_module_has_its_place() {
    let mods = modules(&src());
    let tops: BTreeSet<String> = mods.keys().filter_map(|m| m.first().cloned()).collect();
    for t in &tops {
        assert!(
            ORDER.iter().any(|(n, _)| n == t),
            "`{t}` is not in ORDER: give it its floor (ARCHITECTURE.md)"
        );
    }
    // The test reads real imports: optim's solvers import the seeds.
    let g = graph(&src());
    let solver = src().join("optim/solver.rs");
    assert!(!g[&solver].is_empty(), "no import found in optim/solver.rs");
}

/// A planted tree with the files `files` (path under src, text).
fn planted(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (p, text) in files {
        let path = dir.path().join(p);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir
}

#[test]
fn a_planted_upward_import_fails() {
    let t = planted(&[
        ("lib.rs", "pub mod optim;\npub mod experiment;\n"),
        ("optim/mod.rs", "pub mod solver;\n"),
        (
            "optim/solver.rs",
            "use crate::experiment::{self, outputs::{write_all, Summary}};\n\
             // use crate::report::x; a comment is not an import\n",
        ),
        ("experiment/mod.rs", "pub mod outputs;\n"),
        (
            "experiment/outputs.rs",
            "use crate::optim::solver::Solver;\n",
        ),
    ]);
    // `experiment::{self, outputs::…}` names both files of `experiment`.
    let bad = upward(t.path());
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(
        bad[0].starts_with("optim/solver.rs -> experiment/mod.rs")
            && bad[1].starts_with("optim/solver.rs -> experiment/outputs.rs"),
        "{bad:?}"
    );
    // The same two files import each other: a circle too.
    assert_eq!(
        circles(t.path()),
        vec![vec![
            "experiment/outputs.rs".to_string(),
            "optim/solver.rs".to_string()
        ]]
    );
}

#[test]
fn a_planted_circle_through_three_files_fails() {
    let t = planted(&[
        ("lib.rs", "pub mod optim;\n"),
        ("optim/mod.rs", "pub mod a;\npub mod b;\npub mod c;\n"),
        ("optim/a.rs", "use super::b::B;\n"),
        ("optim/b.rs", "fn f() { crate::optim::c::g(); }\n"),
        (
            "optim/c.rs",
            "use super::{\n    a::A,\n};\n#[cfg(test)]\nmod tests {\n    use super::super::b;\n}\n",
        ),
    ]);
    assert!(upward(t.path()).is_empty());
    assert_eq!(
        circles(t.path()),
        vec![vec![
            "optim/a.rs".to_string(),
            "optim/b.rs".to_string(),
            "optim/c.rs".to_string()
        ]]
    );
}
