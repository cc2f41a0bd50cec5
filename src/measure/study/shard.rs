//! A study in pieces: each run has a stable index and key, so separate processes (a job
//! array's tasks) can each run some of them (`--only`, `--shard`), leaving each run's result in
//! its own folder, `runs/<key>/point.json`, written atomically; `--collect` then merges them into
//! the CSV, table and plots a single process writes. A run whose file exists is complete and
//! is skipped on a rerun, so a preempted array just resumes.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::measure::study::{Case, Point, Setting, Study};

/// One run of a study.
#[derive(Debug, Clone)]
pub struct Run<'a> {
    /// Its place in the study's order, from 0.
    pub index: usize,
    /// Case and setting as a folder name: letters, digits, `.`, `-` and `_`.
    pub key: String,
    pub case: &'a Case,
    pub setting: &'a Setting,
}

/// `<case>-<setting label>`, with anything but letters, digits, `.`, `-` and `_` as `_`.
pub fn run_key(case: &str, setting: &Setting) -> String {
    format!("{case}-{}", setting.label())
        .chars()
        .map(|c| match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '.' | '-' | '_' => c,
            _ => '_',
        })
        .collect()
}

/// Where a run's result goes under a study's output folder.
pub fn point_path(out: &Path, key: &str) -> PathBuf {
    out.join("runs").join(key).join("point.json")
}

/// The runs `--only I,J,..` names, or those of `--shard K/N` (every Nth run from the Kth), in
/// the study's order. Runs, K and the array's tasks count from 1, as Slurm arrays, cargo
/// nextest's partitions and most shard options do.
pub fn select<'a>(
    runs: &'a [Run<'a>],
    only: Option<&[usize]>,
    shard: Option<(usize, usize)>,
) -> std::result::Result<Vec<&'a Run<'a>>, String> {
    match (only, shard) {
        (Some(_), Some(_)) => Err("--only and --shard choose runs two ways; give one".into()),
        (Some(indices), None) => indices
            .iter()
            .map(|&i| {
                runs.iter().find(|r| r.index == i).ok_or(format!(
                    "--only {i}: the study has runs 1 to {} (see --list)",
                    runs.len()
                ))
            })
            .collect(),
        (None, Some((k, n))) => {
            if k == 0 || k > n {
                return Err(format!(
                    "--shard {k}/{n}: K counts from 1 to N (e.g. 1/4 .. 4/4)"
                ));
            }
            Ok(runs.iter().filter(|r| (r.index - 1) % n == k - 1).collect())
        }
        (None, None) => Ok(runs.iter().collect()),
    }
}

/// Parses `K/N`.
pub fn parse_shard(text: &str) -> std::result::Result<(usize, usize), String> {
    let parse = || -> Option<(usize, usize)> {
        let (k, n) = text.split_once('/')?;
        Some((k.trim().parse().ok()?, n.trim().parse().ok()?))
    };
    parse().ok_or(format!("--shard {text:?}: expected K/N, e.g. 1/4"))
}

/// A run's result as JSON: its measured numbers, the errors also as their f64 bit patterns so
/// that a collected study has exactly the single process's errors.
pub fn point_json(run: &Run, point: &Point) -> String {
    let errors: Vec<serde_json::Value> = point
        .errors
        .iter()
        .map(|(name, value)| {
            serde_json::json!({"name": name, "bits": value.to_bits(), "value": value.is_finite().then_some(*value)})
        })
        .collect();
    let notes: Vec<serde_json::Value> = point
        .notes
        .iter()
        .map(|(name, value)| serde_json::json!({"name": name, "bits": value.to_bits()}))
        .collect();
    serde_json::to_string_pretty(&serde_json::json!({
        "index": run.index,
        "key": run.key,
        "case": point.case,
        "setting": point.setting.label(),
        "particles": point.particles,
        "spacing_bits": point.spacing.to_bits(),
        "steps": point.steps,
        "wall_s": point.wall_seconds,
        "errors": errors,
        "notes": notes,
        "unstable": point.unstable,
    }))
    .expect("a JSON value serialises")
}

/// Reads a run's result back, for `run` of `study`.
pub fn read_point(run: &Run, path: &Path) -> Result<Point> {
    let bad = |problem: String| Error::Read {
        path: path.to_path_buf(),
        message: problem,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not a run's result: {e}")))?;
    if v.get("key").and_then(|k| k.as_str()) != Some(run.key.as_str()) {
        return Err(bad(format!(
            "it holds another run than {} (the study changed since it was written?)",
            run.key
        )));
    }
    let number = |name: &str| {
        v.get(name)
            .and_then(|x| x.as_u64())
            .ok_or_else(|| bad(format!("{name} is missing")))
    };
    let bits = |entry: &serde_json::Value| entry.get("bits").and_then(|b| b.as_u64());
    let names = run.case.measure.error_names();
    let errors = v
        .get("errors")
        .and_then(|e| e.as_array())
        .ok_or_else(|| bad("errors are missing".into()))?
        .iter()
        .zip(names)
        .map(|(e, &name)| bits(e).map(|b| (name, f64::from_bits(b))))
        .collect::<Option<Vec<_>>>()
        .filter(|e| e.len() == names.len())
        .ok_or_else(|| bad("its errors do not match the case's measure".into()))?;
    let notes = v
        .get("notes")
        .and_then(|n| n.as_array())
        .ok_or_else(|| bad("notes are missing".into()))?
        .iter()
        .map(|n| {
            Some((
                n.get("name")?.as_str()?.to_string(),
                f64::from_bits(bits(n)?),
            ))
        })
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| bad("its notes are not valid".into()))?;
    Ok(Point {
        case: run.case.name.clone(),
        measure: run.case.measure,
        setting: run.setting.clone(),
        particles: number("particles")? as u32,
        spacing: f32::from_bits(number("spacing_bits")? as u32),
        steps: number("steps")?,
        wall_seconds: v
            .get("wall_s")
            .and_then(|w| w.as_f64())
            .ok_or_else(|| bad("wall_s is missing".into()))?,
        errors,
        notes,
        unstable: v
            .get("unstable")
            .and_then(|u| u.as_str())
            .map(str::to_string),
    })
}

/// The adapter a run was measured on, beside its result.
pub fn adapter_path(out: &Path, key: &str) -> PathBuf {
    point_path(out, key).with_file_name("adapter.txt")
}

/// Writes a run's result and the adapter it ran on into its folder, atomically; the result
/// last, since its file marks the run complete.
pub fn write_point(out: &Path, run: &Run, point: &Point, adapter: &str) -> Result<PathBuf> {
    let path = point_path(out, &run.key);
    let dir = path.parent().expect("a run's folder");
    std::fs::create_dir_all(dir).map_err(|reason| Error::OutputDir {
        path: dir.to_path_buf(),
        reason,
    })?;
    crate::export::write_text(&adapter_path(out, &run.key), &format!("{adapter}\n"))?;
    crate::export::write_text(&path, &point_json(run, point))
}

/// Every run's result under `dir`, in the study's order; the error names every run whose
/// result is missing.
pub fn collect(study: &Study, dir: &Path) -> Result<Vec<Point>> {
    let runs = study.runs();
    let missing: Vec<String> = runs
        .iter()
        .filter(|r| !point_path(dir, &r.key).exists())
        .map(|r| format!("{} {}", r.index, r.key))
        .collect();
    if !missing.is_empty() {
        return Err(Error::Read {
            path: dir.join("runs"),
            message: format!(
                "{} of {} runs have no result yet: {}; run them (--only) and collect again",
                missing.len(),
                runs.len(),
                missing.join(", ")
            ),
        });
    }
    runs.iter()
        .map(|r| read_point(r, &point_path(dir, &r.key)))
        .collect()
}
