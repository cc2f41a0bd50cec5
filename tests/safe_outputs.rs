//! Outputs that nothing planted can redirect and nothing can silently destroy, each case made
//! for real: a link planted where a run writes, a second process into the same folder, a fresh
//! run over an interrupted one, a shorter rerun, a scene named `..`, Ctrl-C in a long frame and
//! a reader that goes away.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::scene_path;

const TINY: &str = "tests/scenes/tiny.toml";

fn wgsph(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args(args)
        .current_dir(cwd)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("run wgsph")
}

fn text(output: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

fn run_tiny(out: &Path, extra: &[&str]) -> Output {
    let scene = scene_path(TINY);
    let mut args = vec!["run", scene.to_str().unwrap(), "--quiet", "--size", "48x32"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", out.to_str().unwrap()]);
    wgsph(&args, out.parent().unwrap())
}

/// Starts a run of `scene` into `out` and waits until `file` under it exists.
fn start_until(scene: &Path, out: &Path, extra: &[&str], file: &str) -> Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args(["run", "--quiet", "--size", "48x32"])
        .args(extra)
        .arg("--out")
        .arg(out)
        .arg(scene)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start wgsph");
    common::wait_for_file(&mut child, &out.join(file));
    child
}

fn files_named(dir: &Path, ext: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(ext))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// A copy of the tiny scene with `edit` applied, written into `dir` as `name`.
fn tiny_variant(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(scene_path(TINY)).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

/// The tiny scene with steps of `dt` instead of 1 ms, as `slow.toml` in `dir`: the same frames,
/// more steps each.
fn slow_tiny(dir: &Path, dt: &str) -> PathBuf {
    tiny_variant(dir, "slow.toml", |t| {
        t.replace("dt = 0.001", &format!("dt = {dt}"))
    })
}

/// A five-frame run of the slow tiny scene into `out`, killed once it has written frame 2:
/// a restart file and partial files left behind. Returns its scene.
fn killed_run(dir: &Path, out: &Path) -> PathBuf {
    let scene = slow_tiny(dir, "0.0002");
    let mut child = start_until(&scene, out, &["--frames", "5"], "frames/frame_00002.png");
    child.kill().unwrap();
    child.wait().unwrap();
    scene
}

#[test]
fn links_planted_where_a_run_writes_are_refused_and_their_targets_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    let victim_dir = dir.path().join("victim_dir");
    std::fs::create_dir(&victim_dir).unwrap();
    // A link at the final name of the last file a run writes.
    let out = dir.path().join("run");
    std::fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("run.json")).unwrap();
    // And at every temporary name the build before this one used.
    for name in ["run.json", "tiny.gif", "tiny.pvd", "restart.bin"] {
        std::os::unix::fs::symlink(&victim, out.join(format!(".{name}.partial"))).unwrap();
    }
    let output = run_tiny(&out, &["--frames", "2"]);
    assert!(!output.status.success(), "{}", text(&output));
    assert!(text(&output).contains("symbolic link"), "{}", text(&output));
    assert!(text(&output).contains("run.json"), "{}", text(&output));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(std::fs::symlink_metadata(out.join("run.json"))
        .unwrap()
        .file_type()
        .is_symlink());
    // A series folder that is a link: refused before anything is written through it.
    let out = dir.path().join("run2");
    std::fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&victim_dir, out.join("frames")).unwrap();
    let output = run_tiny(&out, &["--frames", "2"]);
    assert!(!output.status.success(), "{}", text(&output));
    assert!(text(&output).contains("symbolic link"), "{}", text(&output));
    assert_eq!(std::fs::read_dir(&victim_dir).unwrap().count(), 0);
    // The output folder itself a link.
    let out = dir.path().join("run3");
    std::os::unix::fs::symlink(&victim_dir, &out).unwrap();
    let output = run_tiny(&out, &["--frames", "2"]);
    assert!(!output.status.success(), "{}", text(&output));
    assert_eq!(std::fs::read_dir(&victim_dir).unwrap().count(), 0);
}

#[test]
fn a_write_protected_output_is_not_replaced() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    std::fs::create_dir(&out).unwrap();
    let kept = out.join("run.json");
    std::fs::write(&kept, "an earlier run's record").unwrap();
    std::fs::set_permissions(&kept, std::fs::Permissions::from_mode(0o444)).unwrap();
    let output = run_tiny(&out, &["--frames", "2"]);
    assert!(!output.status.success(), "{}", text(&output));
    assert!(
        text(&output).contains("write-protected"),
        "{}",
        text(&output)
    );
    assert_eq!(
        std::fs::read_to_string(&kept).unwrap(),
        "an earlier run's record"
    );
}

#[test]
fn temporary_files_have_unpredictable_names_and_outputs_the_usual_modes() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    // A long run, stopped while its GIF's partial file exists.
    let scene = slow_tiny(dir.path(), "0.0001");
    let mut child = start_until(&scene, &out, &["--frames", "4"], "frames/frame_00001.png");
    let partials: Vec<String> = files_named(&out, ".partial");
    child.kill().unwrap();
    child.wait().unwrap();
    let gif: Vec<&String> = partials
        .iter()
        .filter(|n| n.starts_with(".tiny.gif."))
        .collect();
    assert_eq!(gif.len(), 1, "{partials:?}");
    assert_ne!(gif[0], ".tiny.gif.partial", "a predictable temporary name");
    let png = std::fs::metadata(out.join("frames/frame_00000.png")).unwrap();
    assert_ne!(
        png.permissions().mode() & 0o044,
        0,
        "outputs lost their read bits"
    );
}

#[test]
fn a_second_run_into_the_same_folder_is_refused_while_the_first_finishes_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    // Frames of about 800 steps: the first run is still stepping for seconds after its first
    // frame, longer than the second needs to start and reach the folder.
    let scene = slow_tiny(dir.path(), "0.00004");
    let first = start_until(&scene, &out, &["--frames", "6"], "frames/frame_00001.png");
    let second = wgsph(
        &[
            "run",
            scene.to_str().unwrap(),
            "--quiet",
            "--frames",
            "6",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(!second.status.success(), "{}", text(&second));
    let said = text(&second);
    assert!(said.contains("another wgsph run"), "{said}");
    assert!(said.contains(&format!("process {}", first.id())), "{said}");
    assert!(said.contains(out.to_str().unwrap()), "{said}");
    let first = first.wait_with_output().unwrap();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    // Every frame of the first run's GIF decodes.
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let file = std::fs::File::open(out.join("tiny.gif")).unwrap();
    let mut decoder = options.read_info(file).unwrap();
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(frames, 6);
}

#[test]
fn a_stale_lock_of_a_dead_process_is_taken_over_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    std::fs::create_dir(&out).unwrap();
    let mut gone = Command::new("true").spawn().unwrap();
    let pid = gone.id();
    gone.wait().unwrap();
    std::fs::write(out.join(".wgsph.lock"), format!("{pid}\n")).unwrap();
    let output = run_tiny(&out, &["--frames", "2"]);
    assert!(output.status.success(), "{}", text(&output));
    assert!(
        text(&output).contains(&format!("took over the lock of process {pid}")),
        "{}",
        text(&output)
    );
}

#[test]
fn a_fresh_run_never_destroys_an_interrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let scene = killed_run(dir.path(), &out);
    let restart = std::fs::read(out.join("restart.bin")).unwrap();
    // The GIF's partial file, which the restart goes on with (and, when the kill came while
    // one was written, another file's).
    let partial = files_named(&out, ".partial");
    assert!(
        partial.iter().any(|n| n.starts_with(".tiny.gif.")),
        "{partial:?}"
    );
    let fresh = |extra: &[&str]| {
        let mut args = vec!["run", scene.to_str().unwrap(), "--quiet", "--size", "48x32"];
        args.extend_from_slice(&["--frames", "5", "--out", out.to_str().unwrap()]);
        args.extend_from_slice(extra);
        wgsph(&args, dir.path())
    };
    let refused = fresh(&[]);
    assert!(!refused.status.success(), "{}", text(&refused));
    for words in ["unfinished run", "--resume", "--overwrite"] {
        assert!(text(&refused).contains(words), "{}", text(&refused));
    }
    assert_eq!(std::fs::read(out.join("restart.bin")).unwrap(), restart);
    assert_eq!(files_named(&out, ".partial"), partial);
    // A changed size is named as the option that changed.
    let resized = {
        let mut args = vec!["run", scene.to_str().unwrap(), "--quiet", "--size", "64x32"];
        args.extend_from_slice(&["--frames", "5", "--resume", "--out", out.to_str().unwrap()]);
        wgsph(&args, dir.path())
    };
    assert!(!resized.status.success());
    assert!(
        text(&resized).contains("image size of 48x32"),
        "{}",
        text(&resized)
    );
    let resumed = fresh(&["--resume"]);
    assert!(resumed.status.success(), "{}", text(&resumed));
    assert!(
        text(&resumed).contains("before the restart"),
        "{}",
        text(&resumed)
    );
    assert_eq!(files_named(&out.join("frames"), ".png").len(), 5);
    assert!(!out.join("restart.bin").exists());
    assert_eq!(files_named(&out, ".partial"), Vec::<String>::new());
}

#[test]
fn overwrite_starts_again_over_an_interrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let scene = killed_run(dir.path(), &out);
    let args = [
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--size",
        "48x32",
        "--frames",
        "3",
        "--overwrite",
        "--out",
        out.to_str().unwrap(),
    ];
    let output = wgsph(&args, dir.path());
    assert!(output.status.success(), "{}", text(&output));
    assert!(!out.join("restart.bin").exists());
    assert!(files_named(&out, ".partial").is_empty());
    assert_eq!(files_named(&out.join("frames"), ".png").len(), 3);
}

#[test]
fn a_shorter_rerun_leaves_exactly_its_own_frames() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let first = run_tiny(&out, &["--frames", "5"]);
    assert!(first.status.success(), "{}", text(&first));
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let second = run_tiny(&out, &["--frames", "3", "--no-ply"]);
    assert!(second.status.success(), "{}", text(&second));
    let expected: Vec<String> = (0..3).map(|f| format!("frame_{f:05}.png")).collect();
    assert_eq!(files_named(&out.join("frames"), ".png"), expected);
    assert_eq!(files_named(&out.join("vtk"), ".vtu").len(), 3);
    assert!(files_named(&out.join("ply"), ".ply").is_empty());
    assert!(text(&second).contains("earlier run"), "{}", text(&second));
    // What is not a frame series of ours stays.
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn a_scene_named_dot_dot_writes_nothing_outside_out() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    let scene = tiny_variant(&scenes, "...toml", |t| t.replace("name = \"tiny\"\n", ""));
    let output = wgsph(&["run", scene.to_str().unwrap(), "--quiet"], dir.path());
    assert!(!output.status.success(), "{}", text(&output));
    assert!(text(&output).contains("`name`"), "{}", text(&output));
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("scenes")]);
}

#[test]
fn ctrl_c_in_a_long_frame_is_honoured_within_a_second() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    // Frames of 500,000 steps each: far longer than the wait below.
    let scene = tiny_variant(dir.path(), "long_frames.toml", |t| {
        t.replace("dt = 0.001", "dt = 0.000002")
            .replace("frame_rate = 30.0", "frame_rate = 1.0")
    });
    // The lock is taken once the pipelines are built; frame 0 needs no steps, so two
    // seconds on the run is well into frame 1 (frame 0's files go out only after it).
    let child = start_until(&scene, &out, &["--frames", "3"], ".wgsph.lock");
    std::thread::sleep(Duration::from_secs(2));
    // SAFETY: a plain kill(2) of our own child process.
    assert_eq!(
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) },
        0
    );
    let asked = Instant::now();
    let output = child.wait_with_output().unwrap();
    let took = asked.elapsed();
    let said = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{said}");
    assert!(
        took < Duration::from_secs(1),
        "stopped {took:?} after Ctrl-C: {said}"
    );
    assert!(said.contains("during frame 1"), "{said}");
    assert!(said.contains("holds frame 0"), "{said}");
    assert!(out.join("restart.bin").exists());
}

#[test]
fn commands_that_print_end_quietly_when_their_reader_goes_away() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_path(TINY);
    for args in [
        vec!["run", scene.to_str().unwrap(), "--plan"],
        vec!["info"],
        vec!["--help"],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let output = Command::new(env!("CARGO_BIN_EXE_wgsph"))
            .args(&args)
            .current_dir(dir.path())
            .env("XDG_RUNTIME_DIR", std::env::temp_dir())
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&output.stderr);
        assert!(!said.contains("panicked"), "{args:?}: {said}");
        use std::os::unix::process::ExitStatusExt;
        let quiet =
            output.status.code() == Some(0) || output.status.signal() == Some(libc::SIGPIPE);
        assert!(quiet, "{args:?}: {:?} {said}", output.status);
    }
}
