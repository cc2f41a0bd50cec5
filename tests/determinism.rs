//! Two runs of one scene on one adapter give byte-identical PNG, GIF, VTK and PLY output: the
//! counting sort orders each cell by id, so every float sum is taken in the same order.

mod common;

use std::path::Path;
use std::process::Command;

use common::scene_path;

fn run_into(out: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args([
            "run", "--quiet", "--frames", "6", "--size", "96x64", "--out",
        ])
        .arg(out)
        .arg(scene_path("scenes/dam_break.toml"))
        .status()
        .unwrap();
    assert!(status.success());
}

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.extend(files(&path));
        } else {
            out.push(path);
        }
    }
    out.sort();
    out
}

#[test]
fn two_runs_write_byte_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run_into(&a);
    run_into(&b);
    // run.json records wall times, which differ run to run; every output of the simulation
    // must not.
    let outputs = |dir: &Path| -> Vec<std::path::PathBuf> {
        files(dir)
            .into_iter()
            .filter(|f| f.file_name().is_none_or(|n| n != "run.json"))
            .collect()
    };
    assert!(a.join("run.json").exists());
    let files_a = outputs(&a);
    let files_b = outputs(&b);
    assert_eq!(files_a.len(), 6 * 3 + 2, "{files_a:?}");
    assert_eq!(files_a.len(), files_b.len());
    for (fa, fb) in files_a.iter().zip(&files_b) {
        assert_eq!(fa.strip_prefix(&a).unwrap(), fb.strip_prefix(&b).unwrap());
        let (bytes_a, bytes_b) = (std::fs::read(fa).unwrap(), std::fs::read(fb).unwrap());
        assert!(
            bytes_a == bytes_b,
            "{} differs between two runs",
            fa.strip_prefix(&a).unwrap().display()
        );
    }
    // The run really moved: the last frame's state differs from the first.
    let first = std::fs::read(a.join("ply/frame_00000.ply")).unwrap();
    let last = std::fs::read(a.join("ply/frame_00005.ply")).unwrap();
    assert_ne!(first, last);
}
