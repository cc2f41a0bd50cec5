//! The library's modules import one another without a circle: each module's `crate::` and
//! `super::` paths (and the paths through a module it imported by name) point only at modules
//! below it, so
//! each can be read, tested and moved on its own. A module and its own submodules may refer to
//! each other. And no source file reaches 600 lines, nor a function 100.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path (`run::folder`, `` for the crate root) -> its source with comments removed.
fn modules() -> BTreeMap<String, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut found = BTreeMap::new();
    let mut folders = vec![root.clone()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                folders.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let relative = path.strip_prefix(&root).unwrap().with_extension("");
            let mut parts: Vec<String> = relative
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if matches!(
                parts.last().map(String::as_str),
                Some("mod" | "lib" | "main")
            ) {
                parts.pop();
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let code: String = text
                .lines()
                .map(|line| line.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            found.insert(parts.join("::"), code);
        }
    }
    found
}

/// The longest module that `path` (`a::b::Item`) starts with.
fn module_of(path: &str, modules: &BTreeMap<String, String>) -> Option<String> {
    let parts: Vec<&str> = path.split("::").collect();
    (1..=parts.len())
        .rev()
        .map(|k| parts[..k].join("::"))
        .find(|candidate| modules.contains_key(candidate))
}

/// Word-character runs joined by `::`, as they stand in `text` after `prefix`.
fn paths_after<'t>(text: &'t str, prefix: &'t str) -> impl Iterator<Item = String> + 't {
    text.match_indices(prefix).filter_map(move |(at, _)| {
        let before = text[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            return None;
        }
        let rest = &text[at + prefix.len()..];
        let end = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .unwrap_or(rest.len());
        Some(rest[..end].trim_end_matches(':').to_string())
    })
}

fn edges(modules: &BTreeMap<String, String>) -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (module, code) in modules {
        let mut targets = BTreeSet::new();
        let mut imported_modules = Vec::new();
        for path in paths_after(code, "crate::") {
            if let Some(target) = module_of(&path, modules) {
                if target == path {
                    imported_modules.push(target.clone());
                }
                targets.insert(target);
            }
        }
        // `use crate::{a::b, c}`: each item of the group.
        for (at, _) in code.match_indices("use crate::{") {
            let group = &code[at + "use crate::{".len()..];
            let group = &group[..group.find(';').unwrap_or(group.len())];
            for item in group.split([',', '{', '}']).map(str::trim) {
                if let Some(target) = module_of(item, modules) {
                    targets.insert(target);
                }
            }
        }
        // `super::x` (and `super::super::x`): the same tree, counted from this module.
        for path in paths_after(code, "super::") {
            let mut rest = path.as_str();
            let mut up = 1;
            while let Some(more) = rest.strip_prefix("super::") {
                rest = more;
                up += 1;
            }
            let parts: Vec<&str> = module.split("::").filter(|p| !p.is_empty()).collect();
            if up > parts.len() {
                continue;
            }
            let base = parts[..parts.len() - up].join("::");
            let full = if base.is_empty() {
                rest.to_string()
            } else {
                format!("{base}::{rest}")
            };
            if let Some(target) = module_of(&full, modules) {
                targets.insert(target);
            }
        }
        // A module imported by name (`use crate::commands;`), then used as `commands::run::x`.
        for imported in imported_modules {
            let name = imported.rsplit("::").next().unwrap().to_string();
            let prefix = format!("{name}::");
            for path in paths_after(code, &prefix) {
                if let Some(target) = module_of(&format!("{imported}::{path}"), modules) {
                    targets.insert(target);
                }
            }
        }
        let related = |other: &String| {
            other == module
                || module.is_empty()
                || other.is_empty()
                || module.starts_with(&format!("{other}::"))
                || other.starts_with(&format!("{module}::"))
        };
        targets.retain(|t| !related(t));
        graph.insert(module.clone(), targets);
    }
    graph
}

/// A circle through `start`, if there is one (depth-first).
fn circle_from(start: &str, graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    let mut stack = vec![(start.to_string(), vec![start.to_string()])];
    let mut seen = BTreeSet::new();
    while let Some((module, trail)) = stack.pop() {
        for next in graph.get(&module).into_iter().flatten() {
            if next == start {
                let mut circle = trail.clone();
                circle.push(start.to_string());
                return Some(circle);
            }
            if seen.insert(next.clone()) {
                let mut longer = trail.clone();
                longer.push(next.clone());
                stack.push((next.clone(), longer));
            }
        }
    }
    None
}

#[test]
fn no_module_imports_itself_through_others() {
    let modules = modules();
    assert!(modules.len() > 50, "read {} modules", modules.len());
    let graph = edges(&modules);
    assert!(
        graph["commands::run"].contains("run"),
        "the graph sees a command's use of the pipeline"
    );
    let circles: BTreeSet<String> = graph
        .keys()
        .filter_map(|m| circle_from(m, &graph))
        .map(|circle| {
            let mut members: Vec<String> = circle[..circle.len() - 1].to_vec();
            members.sort();
            members.join(", ")
        })
        .collect();
    assert!(circles.is_empty(), "import circles among: {circles:#?}");
}

/// Every source file of the library and binary, with its text.
fn source_files() -> Vec<(std::path::PathBuf, String)> {
    let mut files = Vec::new();
    let mut folders = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("src")];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                files.push((path, text));
            }
        }
    }
    files
}

#[test]
fn no_file_over_600_lines_and_no_function_over_100() {
    let mut long = Vec::new();
    for (path, text) in source_files() {
        let lines: Vec<&str> = text.lines().collect();
        if lines.len() >= 600 {
            long.push(format!("{}: {} lines", path.display(), lines.len()));
        }
        // A function runs from its `fn` line to the first line that closes it at its indent.
        for (start, line) in lines.iter().enumerate() {
            let code = line.trim_start();
            let is_fn = ["fn ", "pub fn ", "pub(crate) fn ", "pub(super) fn "]
                .iter()
                .any(|p| code.starts_with(p));
            if !is_fn || line.trim_end().ends_with(';') {
                continue;
            }
            let indent = &line[..line.len() - code.len()];
            let close = format!("{indent}}}");
            if let Some(length) = lines[start + 1..]
                .iter()
                .position(|l| l.trim_end() == close)
            {
                if length + 2 > 100 {
                    long.push(format!(
                        "{}:{}: a function of {} lines",
                        path.display(),
                        start + 1,
                        length + 2
                    ));
                }
            }
        }
    }
    assert!(long.is_empty(), "too long:\n{}", long.join("\n"));
}
