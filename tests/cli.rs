//! The CLI end to end on a tiny scene, and bad input: each a clear error, a non-zero exit and no
//! files left behind.

mod common;

use std::path::{Path, PathBuf};

use common::{scene_path, wgsph};

fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_under(&p));
            } else {
                out.push(p);
            }
        }
    }
    out
}

fn count_ext(files: &[PathBuf], ext: &str) -> usize {
    files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == ext))
        .count()
}

#[test]
fn run_writes_every_output_for_each_frame() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let scene = scene_path("tests/scenes/tiny.toml");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "3",
        "--size",
        "81x47",
    ]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        result.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&result.stderr)
    );
    for field in [
        "adapter",
        "particles",
        "steps",
        "simulated time",
        "wall time",
        "particle-steps/s",
        "files written",
    ] {
        assert!(stdout.contains(field), "summary lacks {field:?}:\n{stdout}");
    }
    let files = files_under(&out);
    assert_eq!(count_ext(&files, "png"), 3);
    assert_eq!(count_ext(&files, "vtu"), 3);
    assert_eq!(count_ext(&files, "ply"), 3);
    assert_eq!(count_ext(&files, "pvd"), 1);
    assert_eq!(count_ext(&files, "gif"), 1);
    assert!(
        files
            .iter()
            .all(|f| !f.to_string_lossy().contains(".partial")),
        "temporary files left: {files:?}"
    );
    let png = image::open(out.join("frames/frame_00002.png")).unwrap();
    assert_eq!((png.width(), png.height()), (81, 47));
    // The GIF loops and holds one frame per output frame.
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(out.join("tiny.gif")).unwrap())
        .unwrap();
    assert_eq!((decoder.width(), decoder.height()), (81, 47));
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(frames, 3);
    assert_eq!(decoder.repeat(), gif::Repeat::Infinite);

    // `inspect` reads a frame back: in the initial lattice the block's bottom layer (25 of the
    // 200 particles) is on the floor.
    let frame0 = out.join("vtk/frame_00000.vtu");
    let result = wgsph(&[
        "inspect",
        frame0.to_str().unwrap(),
        "--scene",
        scene.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(result.status.success(), "{stdout}");
    assert!(stdout.contains("particles        200"), "{stdout}");
    assert!(stdout.contains("floor 12.50%"), "{stdout}");
    assert!(stdout.contains("largest speed    0.0000 m/s"), "{stdout}");
    let result = wgsph(&["inspect", scene.to_str().unwrap()]);
    assert_eq!(result.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&result.stderr).contains("tiny.toml"));
}

#[test]
fn output_flags_choose_what_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("only_png");
    let scene = scene_path("tests/scenes/tiny.toml");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "2",
        "--outputs",
        "png,ply",
        "--no-ply",
    ]);
    assert!(result.status.success());
    let files = files_under(&out);
    assert_eq!(count_ext(&files, "png"), 2);
    // Besides the run's record (run.json, always written), only the PNGs.
    assert_eq!(files.len(), 3, "only PNGs and run.json expected: {files:?}");
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["frames"], 2);
    assert_eq!(record["frame_log"].as_array().unwrap().len(), 2);
    assert_eq!(record["pressure_model"], "yan");
}

#[test]
fn info_names_the_adapter() {
    let result = wgsph(&["info"]);
    assert!(result.status.success());
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        stdout.contains("adapter")
            && stdout.contains("backend")
            && stdout.contains("max_buffer_size")
    );
}

/// Runs a bad scene; asserts a non-zero exit, a message with every `needles` and no output.
fn assert_rejected(scene_text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bad.toml");
    std::fs::write(&scene, scene_text).unwrap();
    let out = dir.path().join("out");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success(), "accepted a bad scene");
    assert_eq!(result.status.code(), Some(1));
    assert!(!stderr.contains("panicked"), "panicked:\n{stderr}");
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "message lacks {needle:?}:\n{stderr}"
        );
    }
    assert!(!out.exists(), "output written for a bad scene");
}

fn tiny_scene_text() -> String {
    std::fs::read_to_string(scene_path("tests/scenes/tiny.toml")).unwrap()
}

/// How the binary refuses a bad scene; what each refusal says is tested on `Scene::from_toml`
/// (src/scene/rejections.rs).
#[test]
fn a_refused_scene_exits_1_naming_the_key_and_writes_nothing() {
    let text = tiny_scene_text().replace(
        "rest_density = 1000.0",
        "rest_density = 1000.0\nrest_densty = 0.2",
    );
    assert_rejected(&text, &["bad.toml", "rest_densty", "line"]);
}

#[test]
fn missing_scene_file_is_rejected() {
    let result = wgsph(&["run", "/nonexistent/scene.toml"]);
    assert!(!result.status.success());
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(stderr.contains("/nonexistent/scene.toml"), "{stderr}");
    // The operating system's reason, once.
    assert_eq!(stderr.matches("os error").count(), 1, "{stderr}");
}

#[test]
fn unwritable_output_folder_is_rejected_without_partial_files() {
    let dir = tempfile::tempdir().unwrap();
    // A regular file where a folder is needed: unwritable even for root.
    let blocker = dir.path().join("not_a_folder");
    std::fs::write(&blocker, b"x").unwrap();
    let out = blocker.join("out");
    let scene = scene_path("tests/scenes/tiny.toml");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success());
    assert!(
        stderr.contains("output folder") && stderr.contains("not_a_folder"),
        "{stderr}"
    );
    assert_eq!(files_under(dir.path()), vec![blocker]);
}

#[test]
fn bad_size_is_rejected() {
    let scene = scene_path("tests/scenes/tiny.toml");
    let result = wgsph(&["run", scene.to_str().unwrap(), "--size", "big"]);
    assert!(!result.status.success());
    assert!(String::from_utf8_lossy(&result.stderr).contains("--size"));
}

#[test]
fn plan_is_printed_without_simulating_and_in_every_run_log() {
    let scene = scene_path("scenes/hydrostatic_tank.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--plan",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success());
    let plan = String::from_utf8_lossy(&result.stdout);
    for pass in [
        "grid_count",
        "scan",
        "reorder",
        "sort_cells",
        "density",
        "forces",
        "integrate",
    ] {
        assert!(plan.contains(pass), "plan lacks {pass}:\n{plan}");
    }
    assert!(
        plan.contains("gravity") && plan.contains("damping") && !plan.contains("surface tension"),
        "{plan}"
    );
    assert!(!out.exists(), "--plan simulated and wrote output");
    let tiny = scene_path("tests/scenes/tiny.toml");
    let result = wgsph(&[
        "run",
        tiny.to_str().unwrap(),
        "--quiet",
        "--frames",
        "1",
        "--outputs",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success());
    let log = String::from_utf8_lossy(&result.stderr);
    assert!(
        log.contains("plan for tiny") && log.contains("viscosity: muller"),
        "{log}"
    );
}

#[test]
fn a_scene_too_large_for_the_adapter_is_rejected_before_anything_is_allocated_or_written() {
    // 200 x 320 x 200 = 12.8 million particles: 614 MB of particle state, beyond lavapipe's
    // 128 MiB storage-binding limit (and most GPUs').
    let text = tiny_scene_text().replace("spacing = 0.02", "spacing = 0.0005");
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("huge.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("out");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("particles fit") && stderr.contains("12800000"),
        "{stderr}"
    );
    assert!(!out.exists(), "output written for a scene that cannot run");
}
