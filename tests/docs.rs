//! The documentation's shape: README fits a screen, results pages stay results (no dated
//! diary lines but each table's one "Measured on" line), and every local link leads to a file.

use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every page in docs/, with their text.
fn pages() -> Vec<(PathBuf, String)> {
    let mut paths = vec![repo().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(repo().join("docs"))
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    paths.extend(docs);
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            (path, text)
        })
        .collect()
}

fn size_of(relative: &str) -> u64 {
    std::fs::metadata(repo().join(relative)).unwrap().len()
}

#[test]
fn the_readme_and_the_benchmarks_stay_short() {
    assert!(size_of("README.md") < 12_000, "README.md is over 12 KB");
    assert!(
        size_of("docs/benchmarks.md") < 30_000,
        "docs/benchmarks.md is over 30 KB"
    );
}

/// Whether `line` holds a date written as YYYY-MM-DD.
fn has_date(line: &str) -> bool {
    let bytes = line.as_bytes();
    bytes.windows(10).any(|w| {
        let digits = |range: std::ops::Range<usize>| w[range].iter().all(u8::is_ascii_digit);
        digits(0..4) && w[4] == b'-' && digits(5..7) && w[7] == b'-' && digits(8..10)
    })
}

#[test]
fn dates_appear_only_on_measured_on_lines() {
    let mut dated = Vec::new();
    for (path, text) in pages() {
        for (number, line) in text.lines().enumerate() {
            if has_date(line) && !line.starts_with("Measured on") {
                dated.push(format!("{}:{}: {line}", path.display(), number + 1));
            }
        }
    }
    assert!(
        dated.is_empty(),
        "a date outside a \"Measured on\" line:\n{}",
        dated.join("\n")
    );
}

#[test]
fn local_links_lead_to_files() {
    let mut broken = Vec::new();
    for (path, text) in pages() {
        let folder = path.parent().unwrap_or(Path::new("."));
        for piece in text.split("](").skip(1) {
            let Some(target) = piece.split(')').next() else {
                continue;
            };
            let target = target.split('#').next().unwrap_or_default();
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            if !folder.join(target).exists() {
                broken.push(format!("{}: {target}", path.display()));
            }
        }
    }
    assert!(
        broken.is_empty(),
        "links to no file:\n{}",
        broken.join("\n")
    );
}

#[test]
fn a_date_is_recognised() {
    assert!(has_date("Measured on 2026-12-25, llvmpipe"));
    assert!(!has_date("1,000,000 particles at 12-25"));
}
