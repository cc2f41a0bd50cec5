//! `wgsph check`: render a scene and compare its frames with golden images.

use anyhow::bail;

use crate::cli::CheckArgs;
use crate::commands::run::apply_frames_and_size;
use crate::golden::{check_scene, Tolerance};
use crate::gpu::GpuContext;
use crate::scene::Scene;

pub fn execute(args: CheckArgs) -> anyhow::Result<()> {
    let mut scene = Scene::load(&args.scene)?;
    apply_frames_and_size(&mut scene, args.frames, args.size.as_ref())?;
    if !(0.0..=100.0).contains(&args.max_differing_percent) {
        bail!(
            "--max-differing-percent must be between 0 and 100, got {}",
            args.max_differing_percent
        );
    }
    let tolerance = Tolerance {
        pixel_threshold: args.pixel_threshold,
        max_differing_fraction: args.max_differing_percent / 100.0,
    };
    let ctx = GpuContext::new()?;
    let report = check_scene(
        &ctx,
        &scene,
        &args.golden,
        tolerance,
        args.bless,
        !args.quiet,
    )?;
    println!("{report}");
    if !report.passed() {
        bail!(
            "{} of {} frames differ from the goldens in {}; actual and difference images are \
             beside each failing golden",
            report.failures(),
            report.frames.len(),
            args.golden.display()
        );
    }
    Ok(())
}
