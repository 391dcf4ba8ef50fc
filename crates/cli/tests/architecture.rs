//! Rules of the workspace's layout that a refactor must keep (ARCHITECTURE.md):
//! - the run directory's file names are spelled in one place, colony-format's `layout.rs`;
//! - no two source files of a crate import each other (`use crate::…`, `super::…` or a
//!   path in code), the crate root aside (its `mod` and `pub use` lines only declare).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<PathBuf> = rd.map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The code of a file without comments and without its `#[cfg(test)] mod tests` block, so
/// that doc text and test-only imports do not count.
fn code(text: &str) -> String {
    let stripped: Vec<&str> = text.lines().map(|l| l.split("//").next().unwrap_or("")).collect();
    let mut out = String::new();
    let mut lines = stripped.iter().peekable();
    while let Some(l) = lines.next() {
        if l.trim() == "#[cfg(test)]" && lines.peek().is_some_and(|n| n.trim_start().starts_with("mod ")) {
            // skip the test module: to the brace that closes it
            let mut depth = 0i32;
            for m in lines.by_ref() {
                depth += m.matches('{').count() as i32 - m.matches('}').count() as i32;
                if depth <= 0 && m.contains('}') {
                    break;
                }
            }
            continue;
        }
        out.push_str(l);
        out.push('\n');
    }
    out
}

#[test]
fn run_file_names_are_defined_only_in_the_format_crate() {
    let root = workspace();
    let mut files = Vec::new();
    for c in std::fs::read_dir(root.join("crates")).unwrap() {
        rust_files(&c.unwrap().path().join("src"), &mut files);
    }
    let mut found = Vec::new();
    for f in &files {
        let text = code(&std::fs::read_to_string(f).unwrap());
        for name in ["\"trajectory.gsd\"", "\"lineage.csv\"", "\"run.json\"", "\"checkpoint.bin\"", "\"summary.json\""]
        {
            if text.contains(name) {
                found.push(format!("{} spells {name}", f.strip_prefix(&root).unwrap().display()));
            }
        }
    }
    let allowed = |s: &String| s.starts_with("crates/format/src/layout.rs");
    let others: Vec<&String> = found.iter().filter(|s| !allowed(s)).collect();
    assert!(others.is_empty(), "file names outside crates/format/src/layout.rs:\n{others:#?}");
    assert_eq!(found.len(), 5, "layout.rs should define each name once: {found:#?}");
}

/// Module path of a source file relative to its crate's `src` (lib.rs / main.rs → "").
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib" | "main")) {
        parts.pop();
    }
    parts.join("::")
}

/// The paths that follow a `crate::` or `super::`: `a::b` itself, or each item of a group
/// `{a::b, c::{d, e}}` (its leading segments).
fn paths_after(rest: &str) -> Vec<String> {
    let is_path = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':';
    if let Some(group) = rest.strip_prefix('{') {
        let (mut depth, mut item, mut items) = (0, String::new(), Vec::new());
        for c in group.chars() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => break,
                '}' => depth -= 1,
                ',' if depth == 0 => items.push(std::mem::take(&mut item)),
                _ if depth == 0 => item.push(c),
                _ => {}
            }
        }
        items.push(item);
        items.iter().map(|i| i.trim().chars().take_while(|&c| is_path(c)).collect()).collect()
    } else {
        vec![rest.chars().take_while(|&c| is_path(c)).collect()]
    }
}

/// Modules named by a path `crate::a::b::c` or `super::x`, as seen from module `from`.
fn referenced(code: &str, from: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let bytes = code.as_bytes();
    for (start, prefix) in [("crate::", None), ("super::", Some(()))] {
        let mut k = 0;
        while let Some(pos) = code[k..].find(start) {
            let at = k + pos;
            k = at + start.len();
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
                continue; // `colony_crate::` and the like
            }
            let base: Vec<String> = if prefix.is_some() {
                let mut m: Vec<String> = from.split("::").filter(|s| !s.is_empty()).map(String::from).collect();
                m.pop();
                m
            } else {
                Vec::new()
            };
            for tail in paths_after(&code[k..]) {
                let mut path = base.clone();
                for seg in tail.split("::").filter(|s| !s.is_empty()) {
                    path.push(seg.to_string());
                    out.insert(path.join("::"));
                }
            }
        }
    }
    out
}

#[test]
fn no_two_files_import_each_other() {
    let root = workspace();
    let mut circles = Vec::new();
    for c in std::fs::read_dir(root.join("crates")).unwrap() {
        let src = c.unwrap().path().join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        let modules: BTreeMap<String, PathBuf> = files.iter().map(|f| (module_of(&src, f), f.clone())).collect();
        let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (m, f) in &modules {
            if m.is_empty() {
                continue;
            }
            let text = code(&std::fs::read_to_string(f).unwrap());
            let targets = referenced(&text, m)
                .into_iter()
                .filter(|t| modules.contains_key(t) && t != m && !t.is_empty())
                .collect();
            edges.insert(m.clone(), targets);
        }
        for (a, ta) in &edges {
            for b in ta {
                if a < b && edges.get(b).is_some_and(|tb| tb.contains(a)) {
                    circles.push(format!("{}: {a} ↔ {b}", src.strip_prefix(&root).unwrap().display()));
                }
            }
        }
    }
    assert!(circles.is_empty(), "two-file import circles:\n{}", circles.join("\n"));
}
