//! `wgsph run`: simulate a scene and write its outputs.

use anyhow::Context;
use clap::Args;
use std::path::PathBuf;

use anyhow::bail;

use crate::gpu::GpuContext;
use crate::run::{run_scene, RunOptions, Takeover};
use crate::scene::{Outputs, Scene};
use crate::sim::{SimOptions, Simulation};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML); without one the bundled default dam break runs.
    pub scene: Option<PathBuf>,
    /// Output folder [default: out/<scene name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write exactly N output frames (frame 0 is the initial state); sets the duration.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Image size, e.g. 800x600.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Outputs to write, overriding the scene's [output] table: any of png,gif,vtk,ply,surface or none.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub outputs: Option<Vec<String>>,
    /// Do not write PNG frames.
    #[arg(long)]
    pub no_png: bool,
    /// Do not write the GIF.
    #[arg(long)]
    pub no_gif: bool,
    /// Do not write VTK files.
    #[arg(long)]
    pub no_vtk: bool,
    /// Do not write PLY files.
    #[arg(long)]
    pub no_ply: bool,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the step's plan (its passes, the effects each applies, its buffers) and exit
    /// without simulating.
    #[arg(long)]
    pub plan: bool,
    /// Go on from the restart file in the output folder (restart.bin) of an interrupted run,
    /// with the same scene, options and build.
    #[arg(long, conflicts_with = "overwrite")]
    pub resume: bool,
    /// Start afresh in an output folder that holds an unfinished run, deleting its restart
    /// file (a fresh run refuses to).
    #[arg(long)]
    pub overwrite: bool,
    /// Allow a run longer than the sane bounds (10,000,000 frames or 1,000,000,000 steps).
    #[arg(long)]
    pub allow_long_run: bool,
    /// Write the restart file after every N frames, overriding [output] restart_interval
    /// (0: never).
    #[arg(long, value_name = "N")]
    pub restart_interval: Option<u32>,
}

/// Parses `WxH`.
pub fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let parse = || -> Option<(u32, u32)> {
        let (w, h) = text.split_once(['x', 'X'])?;
        Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
    };
    parse().with_context(|| format!("--size must look like 800x600, got {text:?}"))
}

pub fn execute(args: RunArgs) -> anyhow::Result<()> {
    let mut scene = load_scene(args.scene.as_ref())?;
    apply_frames_and_size(&mut scene, args.frames, args.size.as_ref())?;
    let mut options = RunOptions::for_scene(&scene);
    options.outputs = choose_outputs(scene.outputs, &args)?;
    options.show_progress = !args.quiet;
    if args.size.is_some() {
        options.image_size_source = "--size";
    }
    options.takeover = match (args.resume, args.overwrite) {
        (true, _) => Takeover::Resume,
        (false, true) => Takeover::Overwrite,
        (false, false) => Takeover::Fresh,
    };
    let mut command: Vec<String> = std::env::args().filter(|a| a != "--overwrite").collect();
    if !args.resume {
        command.push("--resume".into());
    }
    command[0] = "wgsph".into();
    options.resume_command = command.join(" ");
    if let Some(out) = args.out {
        options.out_dir = out;
    }
    if !args.allow_long_run {
        scene.check_run_length()?;
    }
    let plan = Simulation::plan(&scene, scene.fluid_particle_count(), SimOptions::default());
    if args.plan {
        println!("{plan}");
        return Ok(());
    }
    let ctx = GpuContext::new()?;
    crate::run::interrupt::install();
    eprintln!("{plan}");
    let steps = match &scene.adaptive {
        Some(adaptive) => format!(
            "adaptive steps (CFL {}) of at most {} s",
            adaptive.cfl, scene.dt
        ),
        None => format!(
            "{} steps of {} s",
            scene.steps_until_frame(scene.frame_count() - 1),
            scene.dt
        ),
    };
    eprintln!(
        "wgsph: {} on {}: {} frames, {steps}",
        scene.source.display(),
        ctx.adapter_summary(),
        scene.frame_count(),
    );
    let summary = run_scene(&ctx, &scene, &options)?;
    println!("{summary}");
    Ok(())
}

pub(crate) fn load_scene(path: Option<&PathBuf>) -> anyhow::Result<Scene> {
    Ok(match path {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    })
}

/// Applies `--frames` and `--size` to a scene.
pub(crate) fn apply_frames_and_size(
    scene: &mut Scene,
    frames: Option<u32>,
    size: Option<&String>,
) -> anyhow::Result<()> {
    if let Some(frames) = frames {
        scene.set_frame_count(frames)?;
    }
    if let Some(size) = size {
        let (w, h) = parse_size(size)?;
        scene.set_image_size(w, h)?;
    }
    Ok(())
}

/// The outputs after `--outputs` and the `--no-*` flags.
pub fn choose_outputs(scene: Outputs, args: &RunArgs) -> anyhow::Result<Outputs> {
    let mut outputs = scene;
    if let Some(list) = &args.outputs {
        outputs = Outputs {
            png: false,
            gif: false,
            vtk: false,
            ply: false,
            surface: false,
            restart_interval: scene.restart_interval,
        };
        for item in list {
            match item.trim() {
                "png" => outputs.png = true,
                "gif" => outputs.gif = true,
                "vtk" => outputs.vtk = true,
                "ply" => outputs.ply = true,
                "surface" => outputs.surface = true,
                "none" => {}
                other => {
                    bail!("--outputs: unknown output {other:?}; valid: png, gif, vtk, ply, surface, none")
                }
            }
        }
    }
    outputs.png &= !args.no_png;
    outputs.gif &= !args.no_gif;
    outputs.vtk &= !args.no_vtk;
    outputs.ply &= !args.no_ply;
    if let Some(interval) = args.restart_interval {
        outputs.restart_interval = interval;
    }
    Ok(outputs)
}
