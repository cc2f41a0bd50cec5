//! `wgsph study --quick` on a tiny definition (tests/studies/tiny.toml, every measure): the CSV,
//! the table and a plot per case and error exist, with a row per run holding finite numbers.

mod common;

use common::*;

#[test]
fn quick_study_writes_a_row_per_run_a_table_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let definition = scene_path("tests/studies/tiny.toml");
    let result = wgsph(&[
        "study",
        definition.to_str().unwrap(),
        "--quick",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stdout}{stderr}");
    // The study names the adapter it measured on, as this machine's adapter reports itself.
    let adapter = gpu().adapter_summary();
    assert!(stderr.contains(&adapter), "{adapter:?} not in {stderr}");

    let study = wgsph::measure::study::Study::load(&definition, true).unwrap();
    let runs = study.run_count();
    assert_eq!(runs, 9);
    let csv = std::fs::read_to_string(out.join("tiny.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), runs, "{csv}");
    for row in &rows {
        assert_eq!(row.len(), header.len(), "{csv}");
        for name in ["particles", "steps", "wall_s", "error"] {
            let value: f64 = row[column(name)].parse().unwrap_or(f64::NAN);
            assert!(value.is_finite() && value >= 0.0, "{name} in {row:?}");
        }
        assert!(row[column("wall_s")].parse::<f64>().unwrap() > 0.0);
        assert_eq!(row[column("unstable")], "false", "{row:?}");
    }
    assert!(
        rows.iter()
            .any(|r| r[0] == "front" && r[2] == "dfsph tol 0.001 dt 0.002"),
        "no DFSPH point: {csv}"
    );
    let cases: std::collections::BTreeSet<&str> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(cases.len(), 4, "every case has rows");

    let table = std::fs::read_to_string(out.join("tiny.md")).unwrap();
    assert!(table.contains("Adapter: "));
    // One table row per run and error measure (the tank and the front report two each).
    let table_rows = table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| case"))
        .count();
    let two_error_runs = rows
        .iter()
        .filter(|r| r[0] == "tank" || r[0] == "front")
        .count();
    assert_eq!(table_rows, runs + two_error_runs, "{table}");
    assert!(
        table.contains("| yes |"),
        "no Pareto front marked:\n{table}"
    );

    // The front's spacing sweep: its error against spacing and the runs' self-convergence (a/5
    // against a/10 at the measured times the short run reaches).
    let convergence = std::fs::read_to_string(out.join("tiny_convergence.md")).unwrap();
    assert!(
        convergence.contains("front / front self-convergence"),
        "{convergence}"
    );
    let difference_row = convergence
        .lines()
        .find(|l| l.starts_with("| 0.02 | 0.01 |"))
        .unwrap_or_else(|| panic!("no a/5 against a/10 row:\n{convergence}"));
    let difference: f64 = difference_row
        .split('|')
        .nth(3)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!(
        difference.is_finite() && difference > 0.0,
        "{difference_row}"
    );

    for plot in [
        "tank_pressure_slope_error",
        "tank_density_deviation",
        "front_front_rms_error",
        "front_front_rms_error_clock_fitted",
        "energy_energy_drift",
        "float32_divergence_over_spacing",
    ] {
        let image = image::open(out.join(format!("{plot}.png"))).unwrap();
        assert_eq!((image.width(), image.height()), (960, 640));
        // Not blank: the plot drew points and text on its white page.
        let rgb = image.to_rgb8();
        let dark = rgb
            .pixels()
            .filter(|p| p.0.iter().all(|&c| c < 100))
            .count();
        assert!(dark > 500, "{plot}.png looks empty");
    }
}

#[test]
fn a_bad_study_definition_names_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let scene = scene_path("tests/scenes/tiny.toml");
    std::fs::write(
        &path,
        format!(
            "name = \"bad\"\n[[case]]\nname = \"x\"\nscene = \"{}\"\nmeasure = \"hydrostatic\"\n[case.sweep]\ncfl = [-1.0]\n",
            scene.display()
        ),
    )
    .unwrap();
    let result = wgsph(&[
        "study",
        path.to_str().unwrap(),
        "--out",
        dir.path().join("o").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("bad.toml")
            && stderr.contains("case[0].sweep")
            && stderr.contains("positive"),
        "{stderr}"
    );
    std::fs::write(
        &path,
        "name = \"bad\"\n[[case]]\nname = \"x\"\nscene = \"s.toml\"\nmeasure = \"speed\"\n",
    )
    .unwrap();
    let result = wgsph(&["study", path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("bad.toml") && stderr.contains("measure") && stderr.contains("hydrostatic"),
        "{stderr}"
    );
    assert!(
        !dir.path().join("o").exists(),
        "output written for a bad definition"
    );
}

#[test]
fn a_run_that_goes_unstable_is_a_marked_point() {
    // The tiny dam break at a 50 ms fixed step breaks the CFL condition at once (Courant 9.7):
    // the watchdog stops that run, and the study keeps it as an unstable point.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("unstable.toml");
    std::fs::write(
        &path,
        format!(
            "name = \"unstable\"\n[[case]]\nname = \"energy\"\nscene = \"{}\"\nmeasure = \"energy_drift\"\nduration = 0.1\n[case.sweep]\ndt = [0.05]\n",
            scene_path("tests/scenes/tiny.toml").display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let result = wgsph(&[
        "study",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    let csv = std::fs::read_to_string(out.join("unstable.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(rows[0].starts_with("energy,energy_drift,base,") && rows[0].ends_with(",false"));
    assert!(
        rows[1].starts_with("energy,energy_drift,dt 0.05,") && rows[1].ends_with(",true"),
        "{csv}"
    );
    let table = std::fs::read_to_string(out.join("unstable.md")).unwrap();
    assert!(
        table.contains("| dt 0.05 |") && table.contains("| unstable |"),
        "{table}"
    );
    assert!(out.join("energy_energy_drift.png").exists());
}

/// The same quick study run in one process and as two shards in two processes, then collected:
/// the same runs (keys), the same CSV rows but for timings, and bit-equal errors; a collect
/// with a shard missing names its runs; a shard run again skips its finished runs.
#[test]
fn a_sharded_study_collects_to_the_single_process_rows() {
    let dir = tempfile::tempdir().unwrap();
    let (single, sharded) = (dir.path().join("single"), dir.path().join("sharded"));
    let definition = scene_path("tests/studies/tiny.toml");
    let study = |extra: &[&str], out: &std::path::Path| {
        let mut args = vec!["study", definition.to_str().unwrap(), "--quick", "--out"];
        args.push(out.to_str().unwrap());
        args.extend_from_slice(extra);
        let output = wgsph(&args);
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
        (output.status.success(), text)
    };
    let (ok, listed) = study(&["--list"], &single);
    assert!(ok, "{listed}");
    let keys: Vec<String> = listed
        .lines()
        .map(|l| l.split('\t').nth(1).unwrap().to_string())
        .collect();
    assert_eq!(keys.len(), 9, "{listed}");
    assert!(
        listed.starts_with("1\t") && listed.contains("\n9\t"),
        "runs count from 1: {listed}"
    );
    let unique: std::collections::BTreeSet<_> = keys.iter().collect();
    assert_eq!(unique.len(), keys.len(), "keys repeat: {listed}");

    let (ok, text) = study(&[], &single);
    assert!(ok, "{text}");
    let (ok, text) = study(&["--shard", "1/2"], &sharded);
    assert!(ok, "{text}");
    let (ok, text) = study(&["--collect", sharded.to_str().unwrap()], &sharded);
    assert!(!ok, "collected with a shard missing: {text}");
    assert!(text.contains("4 of 9 runs have no result"), "{text}");
    assert!(text.contains(&keys[1]), "names the missing runs: {text}");
    // The second shard in a process of its own, the first again: nothing left to run there.
    let (ok, text) = study(&["--shard", "2/2"], &sharded);
    assert!(ok, "{text}");
    let (ok, text) = study(&["--shard", "1/2"], &sharded);
    assert!(
        ok && text.contains("0 runs done, 5 already complete"),
        "{text}"
    );
    let (ok, text) = study(&["--collect", sharded.to_str().unwrap()], &sharded);
    assert!(ok, "{text}");

    let rows = |out: &std::path::Path| -> Vec<String> {
        let csv = std::fs::read_to_string(out.join("tiny.csv")).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let wall = header.iter().position(|h| *h == "wall_s").unwrap();
        let notes = header.iter().position(|h| *h == "notes").unwrap();
        csv.lines()
            .map(|l| {
                let mut cells: Vec<String> = l.split(',').map(str::to_string).collect();
                // Wall times differ between runs: the column and the notes that time things.
                cells[notes] = cells[notes]
                    .split(';')
                    .filter(|n| !n.split('=').next().unwrap_or("").ends_with("_seconds"))
                    .collect::<Vec<_>>()
                    .join(";");
                cells.remove(wall);
                cells.join(",")
            })
            .collect()
    };
    assert_eq!(rows(&single), rows(&sharded));
    for key in &keys {
        let errors = |out: &std::path::Path| -> Vec<u64> {
            let text =
                std::fs::read_to_string(out.join("runs").join(key).join("point.json")).unwrap();
            let point: serde_json::Value = serde_json::from_str(&text).unwrap();
            point["errors"]
                .as_array()
                .unwrap()
                .iter()
                .map(|e| e["bits"].as_u64().unwrap())
                .collect()
        };
        assert_eq!(errors(&single), errors(&sharded), "{key}: errors differ");
    }
    for file in ["tiny.md", "tiny.csv"] {
        assert!(
            sharded.join(file).exists(),
            "{file} not written by --collect"
        );
    }
}

/// `wgsph slurm` without Slurm: the array's script runs one study run per task index, at most
/// --max-parallel at once, with the options given; the collect script merges them.
#[test]
fn the_slurm_scripts_run_one_run_per_task_and_collect_after() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let definition = scene_path("tests/studies/tiny.toml");
    let result = wgsph(&[
        "slurm",
        definition.to_str().unwrap(),
        "--quick",
        "--out",
        out.to_str().unwrap(),
        "--partition",
        "gpu",
        "--time",
        "30:00",
        "--max-parallel",
        "2",
    ]);
    let said = String::from_utf8_lossy(&result.stdout);
    assert!(result.status.success(), "{said}");
    assert!(said.contains("sbatch --dependency=afterany:"), "{said}");
    let array = std::fs::read_to_string(out.join("slurm").join("array.sbatch")).unwrap();
    let collect = std::fs::read_to_string(out.join("slurm").join("collect.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=1-9%2",
        "#SBATCH --partition=gpu",
        "#SBATCH --time=30:00",
        "#SBATCH --gpus-per-task=1",
        "--quick",
        "--only \"$SLURM_ARRAY_TASK_ID\"",
    ] {
        assert!(array.contains(line), "{line:?} not in:\n{array}");
    }
    assert!(collect.contains("--collect"), "{collect}");
    assert!(!collect.contains("--array"), "{collect}");
    // The task's command, as Slurm would run it with SLURM_ARRAY_TASK_ID=3, runs run 3 alone.
    let command = array
        .lines()
        .find(|l| l.starts_with("exec "))
        .unwrap()
        .replace("exec ", "");
    let status = std::process::Command::new("bash")
        .arg("-c")
        .arg(&command)
        .env("SLURM_ARRAY_TASK_ID", "3")
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let done: Vec<_> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    let study = wgsph::measure::study::Study::load(&definition, true).unwrap();
    let third = study.runs().into_iter().find(|r| r.index == 3).unwrap();
    assert_eq!(done, vec![third.key.clone()]);
}
