//! The project's own golden images (tests/golden/<scene>/, made on lavapipe with
//! `wgsph check scenes/<scene>.toml --golden tests/golden/<scene> --frames 7 --size 160x96 --bless`)
//! and proof that the default tolerance catches a changed colour map, camera or physics parameter.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::*;
use wgsph::measure::golden::{check_scene, Tolerance};
use wgsph::Scene;

const FRAMES: u32 = 7;

fn golden_scene(name: &str) -> Scene {
    let mut scene = load_scene(&format!("scenes/{name}.toml"));
    scene.set_frame_count(FRAMES).unwrap();
    scene.set_image_size(160, 96).unwrap();
    scene
}

fn golden_dir(name: &str) -> PathBuf {
    scene_path(&format!("tests/golden/{name}"))
}

/// A copy of a scene's goldens in a temporary folder, so failing checks write their actual and
/// difference images there.
fn golden_copy(name: &str) -> (tempfile::TempDir, PathBuf) {
    let temp = tempfile::tempdir().unwrap();
    let dir = temp.path().join(name);
    std::fs::create_dir(&dir).unwrap();
    for entry in std::fs::read_dir(golden_dir(name)).unwrap().flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "png")
            && !path.to_string_lossy().contains(".actual.")
            && !path.to_string_lossy().contains(".diff.")
        {
            std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
        }
    }
    (temp, dir)
}

fn assert_matches_goldens(name: &str) {
    let ctx = gpu();
    let report = check_scene(
        &ctx,
        &golden_scene(name),
        &golden_dir(name),
        Tolerance::default(),
        false,
        false,
    )
    .unwrap();
    println!("{report}");
    assert_eq!(report.frames.len(), FRAMES as usize);
    assert!(report.passed(), "{report}");
}

#[test]
fn dam_break_matches_its_goldens() {
    assert_matches_goldens("dam_break");
}

#[test]
fn drop_into_pool_matches_its_goldens() {
    assert_matches_goldens("drop_into_pool");
}

#[test]
fn hydrostatic_tank_matches_its_goldens() {
    assert_matches_goldens("hydrostatic_tank");
}

/// The surface style: depth, thickness, the filter and the shading, frame by frame.
#[test]
fn pool_surface_matches_its_goldens() {
    assert_matches_goldens("pool_surface");
}

fn assert_caught(name: &str, scene: Scene, what: &str) {
    let ctx = gpu();
    let (_temp, dir) = golden_copy(name);
    let report = check_scene(&ctx, &scene, &dir, Tolerance::default(), false, false).unwrap();
    println!("{what}:\n{report}");
    assert!(!report.passed(), "a {what} went unnoticed:\n{report}");
    for frame in report.frames.iter().filter(|f| !f.passed) {
        let stem = frame
            .golden
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        assert!(dir.join(format!("{stem}.actual.png")).exists());
        assert!(dir.join(format!("{stem}.diff.png")).exists());
    }
}

#[test]
fn a_changed_colour_map_is_caught() {
    let mut scene = golden_scene("dam_break");
    scene.render.pressure_max *= 0.5;
    assert_caught(
        "dam_break",
        scene,
        "colour map with half the pressure range",
    );
}

#[test]
fn a_moved_camera_is_caught() {
    let mut scene = golden_scene("dam_break");
    scene.camera.position.z += 0.01;
    assert_caught("dam_break", scene, "camera moved back by 1 cm");
}

#[test]
fn a_changed_physics_parameter_is_caught() {
    let mut scene = golden_scene("dam_break");
    scene.effects.pressure.scale_stiffness(1.1);
    assert_caught("dam_break", scene, "stiffness raised by 10%");
}

/// The CLI end to end: a changed viscosity makes `wgsph check` exit 1, name each frame with its
/// error and the threshold, and leave actual and difference images beside the failing goldens.
#[test]
fn check_command_fails_on_a_changed_viscosity_with_difference_images() {
    let (temp, dir) = golden_copy("dam_break");
    let text = std::fs::read_to_string(scene_path("scenes/dam_break.toml")).unwrap();
    let changed = text.replace("mu = 0.5", "mu = 0.6");
    assert_ne!(text, changed);
    let scene_file = temp.path().join("dam_break.toml");
    std::fs::write(&scene_file, changed).unwrap();
    let run = |scene: &Path| {
        Command::new(env!("CARGO_BIN_EXE_wgsph"))
            .args([
                "check", "--quiet", "--frames", "7", "--size", "160x96", "--golden",
            ])
            .arg(&dir)
            .arg(scene)
            .output()
            .unwrap()
    };
    let out = run(&scene_file);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("frame_00006.png")
            && stdout.contains("FAIL")
            && stdout.contains("threshold"),
        "{stdout}"
    );
    assert!(
        dir.join("frame_00006.diff.png").exists() && dir.join("frame_00006.actual.png").exists()
    );
    // The unchanged scene passes against the same copy and clears the stale difference images.
    let out = run(&scene_path("scenes/dam_break.toml"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(!dir.join("frame_00006.diff.png").exists());
}
