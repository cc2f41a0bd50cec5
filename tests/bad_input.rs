//! Bad input, table-driven: each case a scene, file or flags that must be refused before the
//! GPU sees it, with the exit status, the words the message must hold, and a folder that holds
//! nothing new afterwards. Then random valid-but-odd scenes through validation and `--plan`,
//! which must never panic.

mod common;

use std::path::Path;
use std::process::Command;

use common::scene_path;

/// What a case runs in its own empty folder.
enum Input {
    /// The tiny dam break edited by `(from, to)` replacements, as `scene.toml`, run with
    /// `args` after the scene.
    Tiny(
        &'static [(&'static str, &'static str)],
        &'static [&'static str],
    ),
    /// The periodic box on dummy wall particles, edited likewise.
    PeriodicBox(
        &'static [(&'static str, &'static str)],
        &'static [&'static str],
    ),
    /// The tiny dam break edited likewise, as `scene.toml`, with `wgsph validate` and `args`.
    Validate(
        &'static [(&'static str, &'static str)],
        &'static [&'static str],
    ),
    /// The tiny dam break without its `name`, saved under this file name, with `--plan`.
    Unnamed(&'static str),
    /// `wgsph inspect` on a VTU whose first array's block header is this (UInt64 words in
    /// base64), or on a file of this text when it is not base64.
    Vtu(&'static str),
}

struct Case {
    name: &'static str,
    input: Input,
    status: i32,
    needles: &'static [&'static str],
}

const VTU_HEAD: &str = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"><UnstructuredGrid><Piece NumberOfPoints=\"1\" NumberOfCells=\"1\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"binary\">";
const VTU_TAIL: &str = "</DataArray></Points></Piece></UnstructuredGrid></VTKFile>\n";

const CASES: &[Case] = &[
    Case {
        name: "a wavemaker validation of a scene without a piston",
        input: Input::Validate(&[], &["--case", "wavemaker", "scene.toml"]),
        status: 1,
        needles: &["scene.toml", "`solid.motion`", "piston"],
    },
    Case {
        name: "a wavemaker validation without a scene",
        input: Input::Validate(&[], &["--case", "wavemaker"]),
        status: 1,
        needles: &["--case wavemaker", "flume scenes"],
    },
    Case {
        name: "a wavemaker validation given fewer probe files than scenes",
        input: Input::Validate(
            &[],
            &["--case", "wavemaker", "scene.toml", "scene.toml", "--probes", "probes.csv"],
        ),
        status: 1,
        needles: &["--probes", "1 files for 2 scenes"],
    },
    Case {
        name: "obstacles covering all the fluid",
        input: Input::PeriodicBox(
            &[(
                "max = [0.08, 0.06, 0.06]\n",
                "max = [0.08, 0.06, 0.06]\n\n[[obstacle]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.08, 0.07, 0.06]\n",
            )],
            &["--plan"],
        ),
        status: 1,
        needles: &["scene.toml", "`fluid`", "no particle"],
    },
    Case {
        name: "particle walls with every axis periodic",
        input: Input::PeriodicBox(&[("[\"x\", \"z\"]", "[\"x\", \"y\", \"z\"]")], &["--plan"]),
        status: 1,
        needles: &["scene.toml", "domain.periodic", "no wall", "impulse"],
    },
    Case {
        name: "overlapping fluid blocks",
        input: Input::Tiny(
            &[(
                "max = [0.1, 0.16, 0.1]\n",
                "max = [0.1, 0.16, 0.1]\n\n[[fluid]]\nmin = [0.05, 0.0, 0.0]\nmax = [0.15, 0.1, 0.1]\n",
            )],
            &["--plan"],
        ),
        status: 1,
        needles: &["fluid[1]", "overlaps fluid[0]", "twice the rest density"],
    },
    Case {
        name: "coincident fluid blocks",
        input: Input::Tiny(
            &[(
                "max = [0.1, 0.16, 0.1]\n",
                "max = [0.1, 0.16, 0.1]\n\n[[fluid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.1, 0.16, 0.1]\n",
            )],
            &["--plan"],
        ),
        status: 1,
        needles: &["fluid[1]", "overlaps fluid[0]"],
    },
    Case {
        name: "a duration past the frame bound",
        input: Input::Tiny(&[("duration = 0.1", "duration = 1e8")], &["--plan"]),
        status: 1,
        needles: &["time.duration", "3000000001 frames", "--allow-long-run"],
    },
    Case {
        name: "a duration whose frame count would overflow",
        input: Input::Tiny(&[("duration = 0.1", "duration = 2e8")], &["--plan", "--allow-long-run"]),
        status: 1,
        needles: &["time.duration", "at most 4294967294 frames"],
    },
    Case {
        name: "a step past the steps bound",
        input: Input::Tiny(
            &[("dt = 0.001", "dt = 1e-6"), ("duration = 0.1", "duration = 2000.0")],
            &["--plan"],
        ),
        status: 1,
        needles: &["time.dt", "steps", "--allow-long-run"],
    },
    Case {
        name: "a step of 1e-12 s: 3e10 steps a frame",
        input: Input::Tiny(&[("dt = 0.001", "dt = 1e-12")], &["--plan", "--allow-long-run"]),
        status: 1,
        needles: &["time.dt", "steps a frame"],
    },
    Case {
        name: "--frames past the frame bound, named as the flag",
        input: Input::Tiny(&[], &["--plan", "--frames", "1000000000"]),
        status: 1,
        needles: &["--frames", "1000000000 frames", "--allow-long-run"],
    },
    Case {
        name: "a surface cell giving a grid past the bound",
        input: Input::Tiny(
            &[(
                "[camera]",
                "[output]\nsurface = true\n\n[surface]\ncell_size = 0.001\n\n[camera]",
            )],
            &["--plan"],
        ),
        status: 1,
        needles: &["surface.cell_size", "cells"],
    },
    Case {
        name: "--size 0x0, named as the flag",
        input: Input::Tiny(&[], &["--plan", "--size", "0x0"]),
        status: 1,
        needles: &["--size", "between 1 and"],
    },
    Case {
        // Within a scene's bound, past every adapter's texture side (lavapipe's 16384, the
        // largest GPUs' 32768): refused when the run starts, before any file.
        name: "--size past the adapter's texture limit, named as the flag",
        input: Input::Tiny(&[], &["--frames", "2", "--size", "40000x16"]),
        status: 1,
        needles: &["40000x16 frame", "lower --size"],
    },
    Case {
        name: "--size 100000x100000, named as the flag",
        input: Input::Tiny(&[], &["--plan", "--size", "100000x100000"]),
        status: 1,
        needles: &["--size", "100000"],
    },
    Case {
        name: "a kernel radius factor below one spacing, named as given",
        input: Input::Tiny(
            &[("spacing = 0.02\n", "spacing = 0.02\nkernel_radius_factor = 0.1\n")],
            &["--plan"],
        ),
        status: 1,
        needles: &["particles.kernel_radius_factor"],
    },
    Case {
        name: "too many particles for the adapter, naming the file and the key",
        input: Input::Tiny(&[("spacing = 0.02", "spacing = 0.0005")], &[]),
        status: 1,
        needles: &["scene.toml", "particles.spacing", "particles"],
    },
    Case {
        name: "a default name from a stem with a space",
        input: Input::Unnamed("name with space.toml"),
        status: 1,
        needles: &["`name`", "name with space"],
    },
    Case {
        name: "--resume and --overwrite together",
        input: Input::Tiny(&[], &["--resume", "--overwrite"]),
        status: 2,
        needles: &["--overwrite", "--resume"],
    },
    Case {
        name: "a VTU claiming 2^40 bytes in a block",
        // One block of 2^40 bytes, the last of 2^40, compressed to 100.
        input: Input::Vtu("AQAAAAAAAAAAAAAAAAEAAAAAAAAAAQAAZAAAAAAAAAA="),
        status: 1,
        needles: &["crafted.vtu", "damaged"],
    },
    Case {
        name: "a VTU claiming 2^33 blocks",
        input: Input::Vtu("AAAAAAIAAAAAgAAAAAAAAGQAAAAAAAAA"),
        status: 1,
        needles: &["crafted.vtu", "8589934592 blocks"],
    },
    Case {
        name: "a VTU that is not XML at all",
        input: Input::Vtu("\u{1}\u{2}garbage<<>>"),
        status: 1,
        needles: &["crafted.vtu"],
    },
];

/// Every file under `dir`, relative to it.
fn files_under(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for entry in walk(dir) {
        out.push(entry.strip_prefix(dir).unwrap().display().to_string());
    }
    out.sort();
    out
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for entry in entries.flatten() {
            let path = entry.path();
            out.push(path.clone());
            if entry.file_type().is_ok_and(|t| t.is_dir()) {
                out.extend(walk(&path));
            }
        }
    }
    out
}

fn edited(base: &str, edits: &[(&str, &str)]) -> String {
    let mut text = std::fs::read_to_string(scene_path(base)).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{base} lacks {from:?}");
        text = text.replace(from, to);
    }
    text
}

#[test]
fn bad_scenes_files_and_flags_are_refused_before_anything_is_written() {
    let mut failures = Vec::new();
    for case in CASES {
        let dir = tempfile::tempdir().unwrap();
        let (file, text, args): (&str, String, Vec<String>) = match &case.input {
            Input::Tiny(edits, args) | Input::PeriodicBox(edits, args) => {
                let base = match case.input {
                    Input::Tiny(..) => "tests/scenes/tiny.toml",
                    _ => "tests/scenes/periodic_box.toml",
                };
                let mut all = vec!["run".to_string(), "scene.toml".into()];
                all.extend(args.iter().map(|a| a.to_string()));
                ("scene.toml", edited(base, edits), all)
            }
            Input::Validate(edits, args) => {
                let mut all = vec!["validate".to_string()];
                all.extend(args.iter().map(|a| a.to_string()));
                ("scene.toml", edited("tests/scenes/tiny.toml", edits), all)
            }
            Input::Unnamed(file) => {
                let text = edited("tests/scenes/tiny.toml", &[("name = \"tiny\"\n", "")]);
                (
                    *file,
                    text,
                    vec!["run".into(), file.to_string(), "--plan".into()],
                )
            }
            Input::Vtu(header) => {
                let base64 = header
                    .bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b"+/=".contains(&b));
                let text = match base64 {
                    true => format!("{VTU_HEAD}{header}{VTU_TAIL}"),
                    false => header.to_string(),
                };
                (
                    "crafted.vtu",
                    text,
                    vec!["inspect".into(), "crafted.vtu".into()],
                )
            }
        };
        std::fs::write(dir.path().join(file), &text).unwrap();
        let before = files_under(dir.path());
        let output = Command::new(env!("CARGO_BIN_EXE_wgsph"))
            .args(&args)
            .current_dir(dir.path())
            .env("XDG_RUNTIME_DIR", std::env::temp_dir())
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&output.stderr).to_string();
        let mut problems = Vec::new();
        if output.status.code() != Some(case.status) {
            problems.push(format!(
                "exit {:?}, not {}",
                output.status.code(),
                case.status
            ));
        }
        for needle in case.needles {
            if !said.contains(needle) {
                problems.push(format!("no {needle:?}"));
            }
        }
        if said.contains("panicked") {
            problems.push("a panic".into());
        }
        let after = files_under(dir.path());
        if after != before {
            problems.push(format!("wrote {after:?}"));
        }
        if !problems.is_empty() {
            failures.push(format!("{}: {}\n  {said}", case.name, problems.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_parse_error_quotes_a_huge_line_cut_short() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("wide.toml");
    let line = format!("name = \"x{}", "a".repeat(1_000_000));
    std::fs::write(&scene, line).unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args(["run", scene.to_str().unwrap(), "--plan"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let said = String::from_utf8_lossy(&output.stderr);
    assert!(said.len() < 2000, "{} bytes of error", said.len());
    assert!(said.contains("more characters"), "{said}");
}

mod odd_scenes {
    use proptest::prelude::*;
    use wgsph::sim::{SimOptions, Simulation};
    use wgsph::Scene;

    /// A scene of odd but well-formed values: the domain, spacing, blocks, kernel, time, walls
    /// and outputs drawn from ranges that include the edges of what is valid.
    fn scene_text() -> impl Strategy<Value = String> {
        let side = 0.05f32..2.0;
        (
            (side.clone(), side.clone(), side),
            0.02f32..0.2,
            prop::collection::vec(((0.0f32..1.2, 0.0f32..1.2, 0.0f32..1.2), (0.0f32..1.2, 0.0f32..1.2, 0.0f32..1.2)), 1..4),
            prop::sample::select(vec!["", "kernel_radius_factor = 0.5\n", "kernel_radius_factor = 4.0\n", "kernel_radius = 0.3\n"]),
            (1e-6f32..0.1, 0.0f32..1e9, 0.01f32..1000.0),
            prop::sample::select(vec![
                "[boundary]\nmethod = \"impulse\"\nrestitution = 0.3\n",
                "[boundary]\nmethod = \"dummy_particles\"\n",
                "[boundary]\nmethod = \"particles\"\n",
            ]),
            prop::sample::select(vec!["", "periodic = [\"x\"]\n", "periodic = [\"x\", \"y\", \"z\"]\n"]),
            prop::sample::select(vec!["", "[[obstacle]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.5, 0.5, 0.5]\n"]),
            prop::sample::select(vec!["", "[output]\nsurface = true\n[surface]\ncell_size = 0.01\n"]),
        )
            .prop_map(|((x, y, z), spacing, blocks, kernel, (dt, duration, rate), boundary, periodic, obstacle, surface)| {
                let mut text = format!(
                    "name = \"odd\"\n[domain]\nmin = [0.0, 0.0, 0.0]\nmax = [{x}, {y}, {z}]\n{periodic}\n[particles]\nspacing = {spacing}\n{kernel}\n"
                );
                for ((a, b, c), (d, e, f)) in blocks {
                    text.push_str(&format!(
                        "[[fluid]]\nmin = [{}, {}, {}]\nmax = [{}, {}, {}]\n",
                        a * x, b * y, c * z, d * x, e * y, f * z
                    ));
                }
                text.push_str(&format!(
                    "[material]\nrest_density = 1000.0\n[pressure]\nmethod = \"tait\"\nspeed_of_sound = 20.0\n[gravity]\nacceleration = [0.0, -9.81, 0.0]\n{boundary}[time]\ndt = {dt}\nduration = {duration}\nframe_rate = {rate}\n{obstacle}{surface}"
                ));
                text
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]
        #[test]
        fn validation_and_the_plan_never_panic(text in scene_text()) {
            if let Ok(scene) = Scene::from_toml(&text, std::path::Path::new("odd.toml")) {
                let _ = scene.check_run_length();
                let particles = scene.fluid_particle_count();
                prop_assert!(particles > 0, "a valid scene without fluid:\n{text}");
                let plan = Simulation::plan(&scene, particles, SimOptions::default());
                prop_assert!(!plan.to_string().is_empty());
            }
        }
    }
}
