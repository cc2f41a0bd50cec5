//! `wgsph study`: what accuracy costs in time, swept and plotted.

use crate::cli::StudyArgs;
use crate::gpu::GpuContext;

pub fn execute(args: StudyArgs) -> anyhow::Result<()> {
    let study = match &args.study {
        Some(path) => crate::study::Study::load(path, args.quick)?,
        None => crate::study::Study::default_study(args.quick)?,
    };
    let ctx = GpuContext::new()?;
    let adapter = ctx.adapter_summary();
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
    let points = crate::study::run_study(&ctx, &study, |p| {
        let line = format!(
            "{} / {}: {:.2} s, {}",
            p.case,
            p.setting.label(),
            p.wall_seconds,
            match &p.unstable {
                Some(_) => "unstable".to_string(),
                None => p
                    .errors
                    .iter()
                    .map(|(n, v)| format!("{n} {v:.4e}"))
                    .collect::<Vec<_>>()
                    .join(", "),
            }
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
    let files = crate::study::write_outputs(&args.out, &study, &adapter, &points)?;
    print!("{}", crate::study::markdown(&adapter, &points));
    print!("{}", crate::study::convergence_markdown(&study, &points));
    println!("\nwrote {} files in {}", files.len(), args.out.display());
    Ok(())
}
