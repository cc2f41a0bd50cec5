//! `wgsph study`: what accuracy costs in time, swept and plotted.

use std::path::PathBuf;

use crate::gpu::GpuContext;
use clap::Args;

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study definition (TOML) [default: the bundled scenes/studies/default.toml, with the
    /// scenes and data it names].
    pub study: Option<PathBuf>,
    /// Run each case's `quick` sweep and duration: a few minutes on a software GPU.
    #[arg(long)]
    pub quick: bool,
    /// Where the CSV, table and plots go (and, with --only or --shard, each run's folder).
    #[arg(long, default_value = "out/study")]
    pub out: PathBuf,
    /// Print the study's runs, one a line: index and key, then exit.
    #[arg(long)]
    pub list: bool,
    /// Run only these runs (indices from --list, from 1), each into OUT/runs/KEY/; a run already
    /// there is skipped.
    #[arg(long, value_delimiter = ',', value_name = "I,J,...")]
    pub only: Option<Vec<usize>>,
    /// Run every Nth run from the Kth (K from 1 to N), as --only does.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Merge the runs' results in DIR (written by --only / --shard) into the CSV, table and
    /// plots, in DIR; names any run still missing.
    #[arg(long, value_name = "DIR")]
    pub collect: Option<PathBuf>,
}

pub fn execute(args: StudyArgs) -> anyhow::Result<()> {
    let study = match &args.study {
        Some(path) => crate::measure::study::Study::load(path, args.quick)?,
        None => crate::measure::study::Study::default_study(args.quick)?,
    };
    if args.list {
        for run in study.runs() {
            println!("{}\t{}", run.index, run.key);
        }
        return Ok(());
    }
    if let Some(dir) = &args.collect {
        let points = crate::measure::study::shard::collect(&study, dir)?;
        let adapter = adapters_of(dir, &study)?;
        let files = crate::measure::study::write_outputs(dir, &study, &adapter, &points)?;
        print!("{}", crate::measure::study::markdown(&adapter, &points));
        print!(
            "{}",
            crate::measure::study::convergence_markdown(&study, &points)
        );
        println!(
            "\ncollected {} runs; wrote {} files in {}",
            points.len(),
            files.len(),
            dir.display()
        );
        return Ok(());
    }
    let ctx = GpuContext::new()?;
    let adapter = ctx.adapter_summary();
    if args.only.is_some() || args.shard.is_some() {
        return run_some(&ctx, &study, &args);
    }
    eprintln!(
        "study {} ({} runs{}) on {adapter}",
        study.name,
        study.run_count(),
        if args.quick { ", quick" } else { "" }
    );
    let progress = crate::run::frame_progress(true, study.run_count() as u32);
    progress.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} run {pos}/{len} (ETA {eta}) {msg}",
        )
        .expect("valid template"),
    );
    let points = crate::measure::study::run_study(&ctx, &study, |p| {
        let line = format!(
            "{} / {}: {:.2} s, {}",
            p.case,
            p.setting.label(),
            p.wall_seconds,
            p.summary()
        );
        // A hidden bar (no terminal) prints nothing, so say it plainly then.
        if progress.is_hidden() {
            eprintln!("{line}");
        } else {
            progress.println(line);
        }
        progress.inc(1);
    })?;
    progress.finish_and_clear();
    // Each run's result in its folder too, as the sharded runs leave it.
    for (run, point) in study.runs().iter().zip(&points) {
        crate::measure::study::shard::write_point(&args.out, run, point, &adapter)?;
    }
    let files = crate::measure::study::write_outputs(&args.out, &study, &adapter, &points)?;
    print!("{}", crate::measure::study::markdown(&adapter, &points));
    print!(
        "{}",
        crate::measure::study::convergence_markdown(&study, &points)
    );
    println!("\nwrote {} files in {}", files.len(), args.out.display());
    Ok(())
}

/// `--only` / `--shard`: the chosen runs, each into its own folder under `--out`, skipping
/// those already there; the adapter is recorded beside them for `--collect`.
fn run_some(
    ctx: &GpuContext,
    study: &crate::measure::study::Study,
    args: &StudyArgs,
) -> anyhow::Result<()> {
    use crate::measure::study::shard;
    let shard = args
        .shard
        .as_deref()
        .map(shard::parse_shard)
        .transpose()
        .map_err(anyhow::Error::msg)?;
    let runs = study.runs();
    let chosen = shard::select(&runs, args.only.as_deref(), shard).map_err(anyhow::Error::msg)?;
    let adapter = ctx.adapter_summary();
    let (mut ran, mut skipped) = (0, 0);
    for run in chosen {
        let path = shard::point_path(&args.out, &run.key);
        if path.exists() {
            eprintln!(
                "run {} {}: already complete ({})",
                run.index,
                run.key,
                path.display()
            );
            skipped += 1;
            continue;
        }
        let point = crate::measure::study::run_one(ctx, run.case, run.setting)?;
        shard::write_point(&args.out, run, &point, &adapter)?;
        eprintln!(
            "run {} {}: {:.2} s, {}",
            run.index,
            run.key,
            point.wall_seconds,
            point.summary()
        );
        ran += 1;
    }
    println!(
        "{ran} runs done, {skipped} already complete, in {}",
        args.out.join("runs").display()
    );
    Ok(())
}

/// The adapters the collected runs were measured on, as each run's folder records them.
fn adapters_of(
    dir: &std::path::Path,
    study: &crate::measure::study::Study,
) -> anyhow::Result<String> {
    let mut adapters = std::collections::BTreeSet::new();
    for run in study.runs() {
        let path = crate::measure::study::shard::adapter_path(dir, &run.key);
        if let Ok(text) = std::fs::read_to_string(&path) {
            adapters.insert(text.trim().to_string());
        }
    }
    Ok(adapters.into_iter().collect::<Vec<_>>().join(" and "))
}
