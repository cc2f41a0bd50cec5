//! `wgsph check`: render a scene and compare its frames with golden images.

use std::path::PathBuf;

use anyhow::bail;
use clap::Args;

use crate::commands::run::apply_frames_and_size;
use crate::gpu::GpuContext;
use crate::measure::golden::{check_scene, Tolerance};
use crate::scene::Scene;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Folder of golden images frame_00000.png, frame_00001.png, ...
    #[arg(long, value_name = "DIR")]
    pub golden: PathBuf,
    /// Check exactly N frames (frame 0 is the initial state); sets the duration.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Image size, e.g. 160x90.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// (Re)write the golden images from this run instead of comparing.
    #[arg(long)]
    pub bless: bool,
    /// A pixel differs when a channel is off by more than this (0-255).
    #[arg(long, default_value_t = Tolerance::default().pixel_threshold)]
    pub pixel_threshold: u8,
    /// A frame fails when more than this percentage of its pixels differ.
    #[arg(long, default_value_t = 100.0 * Tolerance::default().max_differing_fraction)]
    pub max_differing_percent: f64,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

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
