//! `wgsph run`: simulate a scene and write its outputs.

use std::path::PathBuf;

use anyhow::bail;

use crate::cli::{parse_size, RunArgs};
use crate::gpu::GpuContext;
use crate::run::{run_scene, RunOptions, Takeover};
use crate::scene::{Outputs, Scene};
use crate::sim::init::lattice_particle_count;
use crate::sim::{SimOptions, Simulation};

pub fn execute(args: RunArgs) -> anyhow::Result<()> {
    let mut scene = load_scene(args.scene.as_ref())?;
    apply_frames_and_size(&mut scene, args.frames, args.size.as_ref())?;
    let mut options = RunOptions::for_scene(&scene);
    options.outputs = choose_outputs(scene.outputs, &args)?;
    options.show_progress = !args.quiet;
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
    let plan = Simulation::plan(
        &scene,
        lattice_particle_count(&scene),
        SimOptions::default(),
    );
    if args.plan {
        println!("{plan}");
        return Ok(());
    }
    let ctx = GpuContext::new()?;
    if args.size.is_some() && options.outputs.any_image() {
        let (w, h) = (scene.camera.width, scene.camera.height);
        crate::render::check_limits(&ctx.limits, w, h, "--size")?;
    }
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
