//! A whole run: simulate, render and export every output frame of a scene.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::error::{Error, Result};
use crate::export::{gif::GifWriter, ply, png, vtk};
use crate::gpu::GpuContext;
use crate::render::Renderer;
use crate::scene::{Outputs, Scene};
use crate::sim::{NeighbourSearch, Simulation};

#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    pub outputs: Outputs,
    pub show_progress: bool,
}

impl RunOptions {
    /// `out/<scene name>/` with the scene's own outputs.
    pub fn for_scene(scene: &Scene) -> Self {
        Self {
            out_dir: Path::new("out").join(&scene.name),
            outputs: scene.outputs,
            show_progress: true,
        }
    }
}

#[derive(Debug, Clone)]
pub struct RunSummary {
    pub adapter: String,
    pub particles: u32,
    pub frames: u32,
    pub steps: u64,
    pub simulated_time: f64,
    pub wall_time: Duration,
    /// Frames the watchdog sent back for a smaller step (adaptive runs).
    pub retried_frames: u32,
    /// Particles integrate's box or obstacle clamp moved over the whole run: with particle
    /// walls a guard that should never act; for the impulse boundary its collisions.
    pub guard_events: u64,
    /// Whether the clamp is the boundary's own collision (impulse) rather than a guard.
    pub clamp_is_boundary: bool,
    /// DFSPH: frames redone because a solve needed more iterations than were recorded.
    pub dfsph_redone_frames: Option<u32>,
    pub out_dir: PathBuf,
    pub files: Vec<PathBuf>,
}

impl RunSummary {
    pub fn particle_steps_per_second(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.wall_time.as_secs_f64().max(1e-9)
    }

    pub fn files_with_extension(&self, ext: &str) -> usize {
        self.files
            .iter()
            .filter(|f| f.extension().is_some_and(|e| e == ext))
            .count()
    }
}

impl std::fmt::Display for RunSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "adapter          {}", self.adapter)?;
        writeln!(f, "particles        {}", self.particles)?;
        writeln!(f, "frames           {}", self.frames)?;
        writeln!(f, "steps            {}", self.steps)?;
        writeln!(f, "simulated time   {:.4} s", self.simulated_time)?;
        writeln!(f, "wall time        {:.2} s", self.wall_time.as_secs_f64())?;
        writeln!(
            f,
            "particle-steps/s {:.3e}",
            self.particle_steps_per_second()
        )?;
        writeln!(
            f,
            "watchdog         {} frames checked, {} retried with a smaller step",
            self.frames, self.retried_frames
        )?;
        if self.clamp_is_boundary {
            writeln!(
                f,
                "wall impulses    {} (the impulse boundary's collisions)",
                self.guard_events
            )?;
        } else {
            writeln!(
                f,
                "guard events     {} (particles the box or obstacle clamp had to move)",
                self.guard_events
            )?;
        }
        if let Some(n) = self.dfsph_redone_frames {
            writeln!(
                f,
                "dfsph            {n} frames redone with every iteration recorded"
            )?;
        }
        let kinds: Vec<String> = ["png", "gif", "vtu", "pvd", "ply"]
            .iter()
            .map(|ext| (ext, self.files_with_extension(ext)))
            .filter(|(_, n)| *n > 0)
            .map(|(ext, n)| format!("{n} {ext}"))
            .collect();
        write!(
            f,
            "files written    {} in {}",
            if kinds.is_empty() {
                "none".to_string()
            } else {
                kinds.join(", ")
            },
            self.out_dir.display()
        )
    }
}

fn make_dir(path: &Path) -> Result<()> {
    std::fs::create_dir_all(path).map_err(|reason| Error::OutputDir {
        path: path.to_path_buf(),
        reason,
    })
}

/// Frame file name shared by the PNG, VTU and PLY series.
pub fn frame_file(frame: u32, ext: &str) -> String {
    format!("frame_{frame:05}.{ext}")
}

/// A progress bar over `frames` output frames on stderr, or a hidden one.
pub fn frame_progress(show: bool, frames: u32) -> ProgressBar {
    let progress = if show {
        ProgressBar::with_draw_target(Some(frames as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    progress.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} frame {pos}/{len} (ETA {eta}) {msg}",
        )
        .expect("valid template"),
    );
    progress
}

/// Retries of one frame, each with half the CFL factor and largest step, before an adaptive
/// run gives up.
pub const MAX_FRAME_RETRIES: u32 = 3;

/// Steps a scene's simulation from one output frame to the next; frame 0 is the initial state
/// with its density and pressure computed. Every frame passes the watchdog
/// (`sim::watchdog`): a failed frame of an adaptive run is retried from its checkpoint with a
/// smaller step; otherwise the run stops with `Error::Unstable`, the checkpoint holding the last
/// good state.
pub struct FrameStepper {
    pub sim: Simulation,
    next_frame: u32,
    frames: u32,
    /// Frames retried so far, over the whole run.
    pub retries: u32,
    /// Guard events (particles integrate's clamp moved) of the last frame and of the run.
    pub frame_guard_events: u32,
    pub guard_events: u64,
    notes: Vec<String>,
}

impl FrameStepper {
    pub fn new(ctx: &GpuContext, scene: &Scene) -> Result<Self> {
        let sim = Simulation::new(ctx, scene, NeighbourSearch::Grid)?;
        sim.prime(ctx);
        Ok(Self {
            sim,
            next_frame: 0,
            frames: scene.frame_count(),
            retries: 0,
            frame_guard_events: 0,
            guard_events: 0,
            notes: Vec::new(),
        })
    }

    /// Advances to the next output frame and returns its index with what the steps took, or
    /// None after the last.
    pub fn advance(
        &mut self,
        ctx: &GpuContext,
        scene: &Scene,
    ) -> Result<Option<(u32, crate::sim::FrameStats)>> {
        if self.next_frame >= self.frames {
            return Ok(None);
        }
        let frame = self.next_frame;
        let time = frame as f64 / scene.frame_rate as f64;
        self.sim.checkpoint(ctx);
        let mut attempts = 0;
        loop {
            let stats = self.sim.advance_to(ctx, time)?;
            let health = self.sim.health(ctx, stats.dt_max)?;
            let Some(problem) = health.problem() else {
                self.frame_guard_events = health.guard_events;
                self.guard_events += health.guard_events as u64;
                self.next_frame += 1;
                return Ok(Some((frame, stats)));
            };
            if scene.adaptive.is_some() && attempts < MAX_FRAME_RETRIES {
                self.sim.restore_checkpoint(ctx);
                let (cfl, dt) = self.sim.tighten_time_step(ctx);
                attempts += 1;
                self.retries += 1;
                self.notes.push(format!(
                    "frame {frame}: watchdog found {problem:?}; retrying the frame with cfl {cfl} and a largest step of {dt:.3e} s"
                ));
                continue;
            }
            let state = self.sim.read_particles(ctx)?;
            let (problem, cause) =
                health.diagnose(&self.sim.params, &self.sim.plan.specialisation, &state);
            return Err(Error::Unstable {
                scene: scene.source.clone(),
                frame,
                time: self.sim.simulated_time(),
                problem,
                cause,
                last_good: None,
            });
        }
    }

    /// Messages about retried frames since the last call.
    pub fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }
}

/// After a failed frame: writes the checkpoint (the frame before it) as VTK into `out` and
/// names it in the error.
fn with_last_good_state(
    ctx: &GpuContext,
    stepper: &FrameStepper,
    out: &Path,
    mut error: Error,
) -> Error {
    if let Error::Unstable {
        frame, last_good, ..
    } = &mut error
    {
        if *frame > 0 && last_good.is_none() {
            let good = *frame - 1;
            let path = out.join(format!("last_good_{}", frame_file(good, "vtu")));
            *last_good = stepper.sim.read_checkpoint(ctx).ok().and_then(|particles| {
                vtk::write_vtu(&path, &particles, &format!("last good state, frame {good}")).ok()
            });
        }
    }
    error
}

/// Runs `scene` on `ctx` and writes the chosen outputs into `options.out_dir`.
pub fn run_scene(ctx: &GpuContext, scene: &Scene, options: &RunOptions) -> Result<RunSummary> {
    let outputs = options.outputs;
    let out = &options.out_dir;
    // The simulation first: a scene too large for the adapter fails before any file exists.
    let start = Instant::now();
    let mut stepper = FrameStepper::new(ctx, scene)?;
    make_dir(out)?;
    for (wanted, sub) in [
        (outputs.png, "frames"),
        (outputs.vtk, "vtk"),
        (outputs.ply, "ply"),
    ] {
        if wanted {
            make_dir(&out.join(sub))?;
        }
    }

    let renderer = outputs.any_image().then(|| Renderer::new(ctx, scene));
    let mut gif = match outputs.gif {
        true => Some(GifWriter::create(
            &out.join(format!("{}.gif", scene.name)),
            scene.camera.width,
            scene.camera.height,
            scene.frame_rate,
        )?),
        false => None,
    };

    let frames = scene.frame_count();
    let progress = frame_progress(options.show_progress, frames);

    let mut files = Vec::new();
    let mut pvd_entries = Vec::new();
    let mut frame_log = Vec::new();
    loop {
        let (frame, stats) = match stepper.advance(ctx, scene) {
            Ok(Some(next)) => next,
            Ok(None) => break,
            Err(error) => {
                progress.finish_and_clear();
                return Err(with_last_good_state(ctx, &stepper, out, error));
            }
        };
        for note in stepper.take_notes() {
            if progress.is_hidden() {
                eprintln!("{note}");
            } else {
                progress.println(note);
            }
        }
        let sim = &stepper.sim;
        if (scene.adaptive.is_some() || stats.dfsph.is_some()) && frame > 0 {
            let mut line = format!(
                "frame {frame}: t = {:.4} s, {} steps, dt {:.3e} .. {:.3e} s",
                sim.simulated_time(),
                stats.steps,
                stats.dt_min,
                stats.dt_max
            );
            if let Some(dfsph) = &stats.dfsph {
                line.push_str(&format!("; {dfsph}"));
            }
            if progress.is_hidden() {
                eprintln!("{line}");
            } else {
                progress.println(line);
            }
        }
        frame_log.push(serde_json::json!({
            "frame": frame,
            "time_s": sim.simulated_time(),
            "steps": stats.steps,
            "dt_min_s": stats.dt_min,
            "dt_max_s": stats.dt_max,
            "guard_events": stepper.frame_guard_events,
            "dfsph": stats.dfsph,
            "dfsph_steps": sim.dfsph_frame_log().map(|log| log.steps),
        }));
        if let Some(renderer) = &renderer {
            let rgba = renderer.render(ctx, sim.particle_buffer(), sim.particle_count())?;
            if outputs.png {
                let path = out.join("frames").join(frame_file(frame, "png"));
                files.push(png::write_png(
                    &path,
                    &rgba,
                    renderer.width,
                    renderer.height,
                )?);
            }
            if let Some(gif) = gif.as_mut() {
                gif.add_frame(&rgba)?;
            }
        }
        if outputs.vtk || outputs.ply {
            let particles = sim.read_particles(ctx)?;
            if outputs.vtk {
                let name = frame_file(frame, "vtu");
                let title = format!("{} t={:.5}", scene.name, sim.simulated_time());
                files.push(vtk::write_vtu(
                    &out.join("vtk").join(&name),
                    &particles,
                    &title,
                )?);
                pvd_entries.push(vtk::PvdEntry {
                    time: sim.simulated_time(),
                    file: format!("vtk/{name}"),
                });
                // Rewritten each frame so an interrupted run still opens in ParaView.
                vtk::write_pvd(&out.join(format!("{}.pvd", scene.name)), &pvd_entries)?;
            }
            if outputs.ply {
                let path = out.join("ply").join(frame_file(frame, "ply"));
                files.push(ply::write_ply(&path, &particles)?);
            }
        }
        progress.set_message(format!("t = {:.3} s", sim.simulated_time()));
        progress.inc(1);
    }
    ctx.wait_idle();
    if outputs.vtk {
        files.push(out.join(format!("{}.pvd", scene.name)));
    }
    if let Some(gif) = gif {
        files.push(gif.finish()?);
    }
    progress.finish_and_clear();

    let sim = &stepper.sim;
    let mut summary = RunSummary {
        adapter: ctx.adapter_summary(),
        particles: sim.particle_count(),
        frames,
        steps: sim.steps_done(),
        simulated_time: sim.simulated_time(),
        wall_time: start.elapsed(),
        retried_frames: stepper.retries,
        guard_events: stepper.guard_events,
        clamp_is_boundary: matches!(
            scene.effects.boundary,
            crate::scene::BoundaryMethod::Impulse(_)
        ),
        dfsph_redone_frames: scene
            .effects
            .pressure
            .dfsph()
            .map(|_| sim.dfsph_redone_frames()),
        out_dir: out.clone(),
        files,
    };
    let record = serde_json::json!({
        "scene": scene.source,
        "name": scene.name,
        "adapter": summary.adapter,
        "pressure_model": scene.effects.pressure.method(),
        "particles": summary.particles,
        "frames": summary.frames,
        "steps": summary.steps,
        "simulated_time_s": summary.simulated_time,
        "wall_time_s": summary.wall_time.as_secs_f64(),
        "particle_steps_per_second": summary.particle_steps_per_second(),
        "retried_frames": summary.retried_frames,
        "guard_events": summary.guard_events,
        "clamp_is_boundary": summary.clamp_is_boundary,
        "dfsph_redone_frames": summary.dfsph_redone_frames,
        "frame_log": frame_log,
    });
    let text = serde_json::to_string_pretty(&record).expect("json of plain values");
    summary
        .files
        .push(crate::export::write_text(&out.join("run.json"), &text)?);
    Ok(summary)
}
