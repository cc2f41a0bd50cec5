//! What the docs say that the code decides: docs/cli.md is generated from the flags' own
//! definitions, docs/scene-reference.md from the scene schema, and the scene README offers as a first one parses to what it says. Run with
//! `WGSPH_UPDATE_REFERENCES=1` to rewrite a stale generated file.

use std::path::{Path, PathBuf};

fn repo_file(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// Fails when the checked-in `relative` differs from `generated`, or rewrites it on request.
fn check_or_update(relative: &str, generated: &str) {
    let path = repo_file(relative);
    if std::env::var_os("WGSPH_UPDATE_REFERENCES").is_some() {
        std::fs::write(&path, generated).unwrap();
        return;
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    if checked_in != generated {
        let line = checked_in
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .map_or_else(|| "its end".to_string(), |i| format!("line {}", i + 1));
        panic!(
            "{relative} is stale (it first differs at {line}): regenerate it with \
             WGSPH_UPDATE_REFERENCES=1 cargo test --test references"
        );
    }
}

#[test]
fn the_cli_reference_is_generated_from_the_flags() {
    let options = clap_markdown::MarkdownOptions::new()
        .title("wgsph command line".to_string())
        .show_footer(false)
        .show_table_of_contents(true);
    let generated = clap_markdown::help_markdown_custom::<wgsph::cli::Cli>(&options);
    check_or_update("docs/cli.md", &generated);
}

#[test]
fn the_scene_reference_is_generated_from_the_schema() {
    check_or_update(
        "docs/scene-reference.md",
        &wgsph::scene::reference::markdown(&wgsph::sim::plan::costs::note),
    );
}

#[test]
fn the_first_scene_in_the_readme_is_what_it_says() {
    let readme = std::fs::read_to_string(repo_file("README.md")).unwrap();
    let section = readme
        .split("## A scene of your own")
        .nth(1)
        .expect("README has a section \"A scene of your own\"");
    let scene_text = section
        .split("```toml\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("that section holds a toml block");
    assert_eq!(scene_text.lines().count(), 10, "README calls it ten lines");
    let scene = wgsph::Scene::from_toml(scene_text, Path::new("column.toml")).unwrap();
    assert_eq!(scene.name, "column");
    assert_eq!(scene.fluid_particle_count(), 5760);
    assert_eq!(scene.frame_count(), 31);
    assert!(section.contains("5,760 particles") && section.contains("31"));
}
