//! `wgsph bench --outputs`: what each output costs per frame, and whether a run's outputs
//! overlap its steps (a run with every output against its steps alone and its outputs alone).

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::error::Result;
use crate::export::{gif::GifWriter, ply, png, vtk};
use crate::gpu::GpuContext;
use crate::render::Renderer;
use crate::run::{run_scene, write_outputs_only, RunOptions};
use crate::scene::{Outputs, Scene};
use crate::sim::{NeighbourSearch, Simulation};

/// Per-frame cost of each output of one scene's initial state, best of three, in ms.
#[derive(Debug, Clone)]
pub struct OutputCosts {
    pub scene: String,
    pub particles: u32,
    pub image: (u32, u32),
    /// The particles copied to the host.
    pub readback_ms: f64,
    /// The frame rendered and copied to the host.
    pub render_ms: f64,
    pub png_ms: f64,
    /// One GIF frame: palette quantisation, LZW compression, writing.
    pub gif_ms: f64,
    pub vtk_ms: f64,
    pub ply_ms: f64,
}

fn best_of_three(mut work: impl FnMut() -> Result<()>) -> Result<f64> {
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        work()?;
        best = best.min(start.elapsed().as_secs_f64());
    }
    Ok(1e3 * best)
}

/// Times each output of `scene`'s initial state, writing into `dir`.
pub fn output_costs(ctx: &GpuContext, scene: &Scene, dir: &Path) -> Result<OutputCosts> {
    let sim = Simulation::new(ctx, scene, NeighbourSearch::Grid)?;
    sim.prime(ctx);
    ctx.wait_idle();
    let renderer = Renderer::new(ctx, scene);
    let (w, h) = (scene.camera.width, scene.camera.height);
    let render = || renderer.render_at(ctx, sim.particle_buffer(), sim.particle_count(), 0.0);
    render()?;
    let render_ms = best_of_three(|| render().map(drop))?;
    let readback_ms = best_of_three(|| sim.read_particles(ctx).map(drop))?;
    let rgba = render()?;
    let particles = sim.read_particles(ctx)?;
    let png_ms = best_of_three(|| png::write_png(&dir.join("frame.png"), &rgba, w, h).map(drop))?;
    let mut gif = GifWriter::create(&dir.join("frames.gif"), w, h, scene.frame_rate)?;
    let gif_ms = best_of_three(|| gif.add_frame(&rgba))?;
    gif.finish()?;
    let vtk_ms =
        best_of_three(|| vtk::write_vtu(&dir.join("frame.vtu"), &particles, "bench").map(drop))?;
    let ply_ms = best_of_three(|| ply::write_ply(&dir.join("frame.ply"), &particles).map(drop))?;
    Ok(OutputCosts {
        scene: scene.name.clone(),
        particles: sim.particle_count(),
        image: (w, h),
        readback_ms,
        render_ms,
        png_ms,
        gif_ms,
        vtk_ms,
        ply_ms,
    })
}

/// A run of `frames` frames of one step each with every output, beside its steps alone and
/// its outputs alone.
#[derive(Debug, Clone)]
pub struct OverlapRun {
    pub scene: String,
    pub particles: u32,
    pub frames: u32,
    pub steps_only_s: f64,
    pub outputs_only_s: f64,
    pub both_s: f64,
    /// Resident memory of the process (KiB), the largest in the first and in the last quarter
    /// of the run with every output.
    pub rss_first_quarter_kib: u64,
    pub rss_last_quarter_kib: u64,
}

impl OverlapRun {
    /// The run with every output over the larger of its two parts: 1 when they overlap fully,
    /// up to 2 when they add up.
    pub fn overlap_ratio(&self) -> f64 {
        self.both_s / self.steps_only_s.max(self.outputs_only_s)
    }
}

fn resident_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

/// Samples the resident memory every 20 ms while `work` runs.
fn with_memory_samples<T>(work: impl FnOnce() -> T) -> (T, Vec<(Duration, u64)>) {
    let running = Arc::new(AtomicBool::new(true));
    let flag = running.clone();
    let sampler = std::thread::spawn(move || {
        let start = Instant::now();
        let mut samples = Vec::new();
        while flag.load(Ordering::SeqCst) {
            samples.push((start.elapsed(), resident_kib()));
            std::thread::sleep(Duration::from_millis(20));
        }
        samples
    });
    let result = work();
    running.store(false, Ordering::SeqCst);
    (result, sampler.join().unwrap_or_default())
}

/// Runs `scene` with one step per output frame for `frames` frames: steps alone, outputs
/// alone, both; in `dir`.
pub fn overlap_run(ctx: &GpuContext, scene: &Scene, frames: u32, dir: &Path) -> Result<OverlapRun> {
    let mut scene = scene.clone();
    // An adaptive scene's `dt` is only its largest step: its frames get the step the CFL
    // condition allows the fluid at rest (DFSPH's, with no speed of sound, stays `dt`).
    if let Some(adaptive) = scene.adaptive.take() {
        let c = scene
            .effects
            .pressure
            .speed_of_sound(scene.material.rest_density);
        if c > 0.0 {
            scene.dt = scene.dt.min(adaptive.cfl * scene.kernel_radius / c);
        }
    }
    scene.frame_rate = 1.0 / scene.dt;
    scene.set_frame_count(frames)?;
    let every = Outputs {
        png: true,
        gif: true,
        vtk: true,
        ply: true,
        surface: false,
        restart_interval: 1,
    };
    let none = Outputs {
        png: false,
        gif: false,
        vtk: false,
        ply: false,
        surface: false,
        restart_interval: 0,
    };
    let options = |outputs: Outputs, name: &str| RunOptions {
        out_dir: dir.join(name),
        outputs,
        show_progress: false,
        takeover: crate::run::Takeover::Overwrite,
        resume_command: String::new(),
        image_size_source: "[camera] width and height",
    };
    let steps_only = run_scene(ctx, &scene, &options(none, "steps"))?.wall_time;
    let outputs_only = write_outputs_only(ctx, &scene, &options(every, "outputs"), frames)?;
    let (both, memory) = with_memory_samples(|| run_scene(ctx, &scene, &options(every, "both")));
    let both = both?;
    let quarter = memory.last().map_or(Duration::ZERO, |s| s.0) / 4;
    let end = memory.last().map_or(Duration::ZERO, |s| s.0);
    let largest = |from: Duration, to: Duration| {
        memory
            .iter()
            .filter(|(t, _)| *t >= from && *t <= to)
            .map(|s| s.1)
            .max()
            .unwrap_or(0)
    };
    Ok(OverlapRun {
        scene: scene.name.clone(),
        particles: both.particles,
        frames,
        steps_only_s: steps_only.as_secs_f64(),
        outputs_only_s: outputs_only.as_secs_f64(),
        both_s: both.wall_time.as_secs_f64(),
        rss_first_quarter_kib: largest(Duration::ZERO, quarter),
        rss_last_quarter_kib: largest(end.saturating_sub(quarter), end),
    })
}
