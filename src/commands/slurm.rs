//! `wgsph slurm`: a study as a Slurm job array. Task K runs `wgsph study --only K` into the
//! shared output folder; a second job, started once the array has ended, runs `--collect`.
//! Nothing in the scripts is site-specific beyond the options given.

use clap::Args;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context};

#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// The study definition (TOML) [default: the bundled scenes/studies/default.toml].
    pub study: Option<PathBuf>,
    /// Each task's quick sweep (as `wgsph study --quick`).
    #[arg(long)]
    pub quick: bool,
    /// The study's output folder, on storage every node sees: runs/, the CSV, table and plots,
    /// and slurm/ with the scripts and logs.
    #[arg(long)]
    pub out: PathBuf,
    /// The partition to run in [default: the cluster's].
    #[arg(long)]
    pub partition: Option<String>,
    /// GPUs each task asks for (0: no GPU request, e.g. for a CPU-only Vulkan driver).
    #[arg(long, default_value_t = 1)]
    pub gpus_per_task: u32,
    /// Each task's time limit, in Slurm's format (e.g. 30:00 or 2:00:00).
    #[arg(long)]
    pub time: Option<String>,
    /// At most this many tasks at once (the array's `%N`).
    #[arg(long)]
    pub max_parallel: Option<u32>,
    /// Submit the array and the collect job with sbatch, and print their job ids.
    #[arg(long)]
    pub submit: bool,
}

/// A path as the scripts name it: absolute, since tasks start in Slurm's working folder.
fn absolute(path: &Path) -> anyhow::Result<PathBuf> {
    let path = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()?.join(path)
    };
    Ok(path)
}

/// Single quotes for the shell.
fn quoted(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// The two scripts: the array (one task a run) and the collect job.
pub fn scripts(
    args: &SlurmArgs,
    study_name: &str,
    runs: usize,
    wgsph: &Path,
    study: Option<&Path>,
    out: &Path,
) -> (String, String) {
    let logs = out.join("slurm");
    let header = |name: &str, log: &str| {
        let mut lines = vec![
            "#!/bin/bash".to_string(),
            format!("#SBATCH --job-name={name}"),
            format!("#SBATCH --output={}", logs.join(log).display()),
            "#SBATCH --ntasks=1".to_string(),
        ];
        if let Some(p) = &args.partition {
            lines.push(format!("#SBATCH --partition={p}"));
        }
        if let Some(t) = &args.time {
            lines.push(format!("#SBATCH --time={t}"));
        }
        lines
    };
    let study_arg = study.map(|s| format!(" {}", quoted(s))).unwrap_or_default();
    let quick = if args.quick { " --quick" } else { "" };
    let mut array = header(&format!("wgsph-{study_name}"), "run-%a.log");
    let parallel = args
        .max_parallel
        .map(|n| format!("%{n}"))
        .unwrap_or_default();
    array.insert(1, format!("#SBATCH --array=1-{runs}{parallel}"));
    if args.gpus_per_task > 0 {
        array.push(format!("#SBATCH --gpus-per-task={}", args.gpus_per_task));
    }
    array.extend([
        "set -euo pipefail".to_string(),
        "# One run of the study: its index is the array task's.".to_string(),
        format!(
            "exec {} study{study_arg}{quick} --out {} --only \"$SLURM_ARRAY_TASK_ID\"",
            quoted(wgsph),
            quoted(out)
        ),
    ]);
    let mut collect = header(&format!("wgsph-{study_name}-collect"), "collect.log");
    collect.extend([
        "set -euo pipefail".to_string(),
        "# After the array: the CSV, table and plots of every run (names any that failed)."
            .to_string(),
        format!(
            "exec {} study{study_arg}{quick} --out {} --collect {}",
            quoted(wgsph),
            quoted(out),
            quoted(out)
        ),
    ]);
    (array.join("\n") + "\n", collect.join("\n") + "\n")
}

fn sbatch(args: &[&str]) -> anyhow::Result<String> {
    let output = Command::new("sbatch")
        .args(args)
        .output()
        .context("sbatch could not be started (is Slurm installed and on PATH?)")?;
    if !output.status.success() {
        bail!(
            "sbatch {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    // --parsable prints the job id, with ";cluster" on multi-cluster sites.
    let text = String::from_utf8_lossy(&output.stdout);
    Ok(text.trim().split(';').next().unwrap_or("").to_string())
}

pub fn execute(args: SlurmArgs) -> anyhow::Result<()> {
    let study = match &args.study {
        Some(path) => crate::measure::study::Study::load(path, args.quick)?,
        None => crate::measure::study::Study::default_study(args.quick)?,
    };
    let out = absolute(&args.out)?;
    let study_path = args.study.as_deref().map(absolute).transpose()?;
    let wgsph = std::env::current_exe().context("the path of this wgsph binary")?;
    let (array, collect) = scripts(
        &args,
        &study.name,
        study.run_count(),
        &wgsph,
        study_path.as_deref(),
        &out,
    );
    let dir = out.join("slurm");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let array_path = crate::export::write_text(&dir.join("array.sbatch"), &array)?;
    let collect_path = crate::export::write_text(&dir.join("collect.sbatch"), &collect)?;
    println!(
        "{} runs of study {} as a job array: {} and {}",
        study.run_count(),
        study.name,
        array_path.display(),
        collect_path.display()
    );
    if args.submit {
        let array_job = sbatch(&["--parsable", &array_path.display().to_string()])?;
        let collect_job = sbatch(&[
            "--parsable",
            &format!("--dependency=afterany:{array_job}"),
            &collect_path.display().to_string(),
        ])?;
        println!("submitted: array job {array_job}, collect job {collect_job} (after the array)");
    } else {
        println!(
            "submit with: jobid=$(sbatch --parsable {}) && sbatch --dependency=afterany:$jobid {}",
            array_path.display(),
            collect_path.display()
        );
    }
    Ok(())
}
