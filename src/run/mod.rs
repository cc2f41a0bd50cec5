//! A whole run: the frame stepper under the watchdog feeding the output sinks, every output
//! frame of a scene, then the summary and run.json.

mod capture;
pub mod folder;
pub mod interrupt;
mod probe_log;
pub mod restart;
mod sinks;
mod stepper;
mod summary;
pub mod writer;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::error::Result;
use crate::gpu::GpuContext;
use crate::scene::{BoundaryMethod, Outputs, Scene};

pub use folder::{OutputFolder, Takeover};
pub use probe_log::{ProbeColumnSummary, ProbeLog};
pub use sinks::OutputSinks;
pub use stepper::{FrameStepper, MAX_FRAME_RETRIES};
pub use summary::RunSummary;

use capture::{FrameCapture, PendingFrame};
use restart::{restart_path, Fingerprints, Restart};
use writer::{OutputWriter, RestartLog, RestartTarget};

#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    pub outputs: Outputs,
    pub show_progress: bool,
    /// Whether to start afresh (deleting an unfinished run's restart file, or refusing to), or
    /// go on from the restart file in `out_dir`.
    pub takeover: Takeover,
    /// The command that resumes this run, for the message an interruption prints.
    pub resume_command: String,
    /// What set the image size, for a size the adapter cannot render to name: the scene's
    /// camera, or the CLI's `--size`.
    pub image_size_source: &'static str,
}

impl RunOptions {
    /// `out/<scene name>/` with the scene's own outputs.
    pub fn for_scene(scene: &Scene) -> Self {
        Self {
            out_dir: Path::new("out").join(&scene.name),
            outputs: scene.outputs,
            show_progress: true,
            takeover: Takeover::Fresh,
            resume_command: format!("wgsph run {} --resume", scene.source.display()),
            image_size_source: "[camera] width and height",
        }
    }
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

/// A line above the progress bar, or on stderr when the bar is hidden (no terminal).
fn say(progress: &ProgressBar, line: String) {
    if progress.is_hidden() {
        eprintln!("{line}");
    } else {
        progress.println(line);
    }
}

/// The outputs alone: `frames` frames of the scene's initial state captured and written as a
/// run writes them (read-back, encoding, files), with no step between them. For `wgsph bench
/// --outputs`, beside a run's steps alone and a run with both.
pub fn write_outputs_only(
    ctx: &GpuContext,
    scene: &Scene,
    options: &RunOptions,
    frames: u32,
) -> Result<Duration> {
    let sim = crate::sim::Simulation::new(ctx, scene, crate::sim::NeighbourSearch::Grid)?;
    sim.prime(ctx);
    ctx.wait_idle();
    let start = Instant::now();
    let _folder = OutputFolder::claim(&options.out_dir, options.takeover)?;
    let sinks = OutputSinks::open(scene, options.outputs, &options.out_dir, None)?;
    let capture = FrameCapture::new(ctx, scene, options.outputs);
    let mut writer = OutputWriter::start(
        sinks,
        RestartTarget {
            path: restart_path(&options.out_dir),
            resume_command: String::new(),
            last_frame: None,
        },
    );
    let mut in_flight: Option<PendingFrame> = None;
    for frame in 0..frames {
        let pending = capture.record(ctx, &sim, frame, false);
        if let Some(previous) = in_flight.replace(pending) {
            writer.write(capture.wait(ctx, previous)?, None)?;
        }
    }
    if let Some(last) = in_flight {
        writer.write(capture.wait(ctx, last)?, None)?;
    }
    writer.finish()?;
    Ok(start.elapsed())
}

/// The fingerprints a restart file of this run must carry: the scene, the outputs and the
/// shaders this build composes for the scene.
pub fn fingerprints(scene: &Scene, outputs: Outputs, sim: &crate::sim::Simulation) -> Fingerprints {
    let mut shaders: Vec<String> =
        crate::sim::passes::shaders::every_compute_shader(sim.plan.specialisation)
            .into_iter()
            .map(|(_, source)| source)
            .collect();
    shaders.push(crate::sim::passes::shaders::impostor());
    shaders.push(crate::sim::passes::shaders::surface());
    Fingerprints::new(scene, outputs, &shaders)
}

/// Runs `scene` on `ctx` and writes the chosen outputs into `options.out_dir`; with
/// `options.takeover` resuming, goes on from the restart file there.
pub fn run_scene(ctx: &GpuContext, scene: &Scene, options: &RunOptions) -> Result<RunSummary> {
    // The simulation first: a scene too large for the adapter fails before any file exists.
    if options.outputs.any_image() {
        crate::render::check_limits(
            &ctx.limits,
            scene.camera.width,
            scene.camera.height,
            options.image_size_source,
        )?;
    }
    let start = Instant::now();
    let mut stepper = FrameStepper::new(ctx, scene)?;
    stepper.sim.stop_when(interrupt::stop_requested);
    let mut run = OpenRun::open(ctx, scene, options, &mut stepper)?;
    let frames = scene.frame_count();
    let progress = frame_progress(options.show_progress, frames);
    progress.set_position(stepper.next_frame() as u64);
    for note in &run.folder.notes {
        say(&progress, note.clone());
    }
    if let Some(restart) = &run.resumed {
        say_resumed(&progress, restart, frames, &run.restart_file);
    }
    let interval = options.outputs.restart_interval;
    // With particle walls the clamp is a guard whose every move is news; for the impulse
    // boundary it is the collision itself.
    let walls_hold_by_themselves = !matches!(scene.effects.boundary, BoundaryMethod::Impulse(_));
    // The frame whose read-backs are in flight, with its restart file's log when one is due.
    let mut in_flight: Option<(PendingFrame, Option<RestartLog>)> = None;
    loop {
        let advanced = stepper.advance(ctx, scene);
        // The previous frame's copies went out before these steps: hand them to the writer.
        if let Some((pending, log)) = in_flight.take() {
            let captured = run.capture.wait(ctx, pending)?;
            run.writer.write(captured, log)?;
        }
        let (frame, stats) = match advanced {
            Ok(Some(next)) => next,
            Ok(None) => break,
            Err(error) => {
                progress.finish_and_clear();
                return Err(run.failed(ctx, &stepper, options, error));
            }
        };
        for note in stepper.take_notes() {
            say(&progress, note);
        }
        let sim = &stepper.sim;
        say_frame(
            &progress,
            scene,
            &stepper,
            frame,
            &stats,
            walls_hold_by_themselves,
        );
        run.frame_log.push(frame_entry(&stepper, frame, &stats));
        let signal = interrupt::requested();
        let last = frame + 1 == frames;
        let restart_due =
            signal.is_some() || (interval > 0 && (frame + 1) % interval == 0 && !last);
        let log = restart_due.then(|| run.restart_log(&stepper, start));
        in_flight = Some((run.capture.record(ctx, sim, frame, restart_due), log));
        progress.set_message(format!("t = {:.3} s", sim.simulated_time()));
        progress.inc(1);
        if let Some(signal) = signal {
            let (pending, log) = in_flight.take().expect("just recorded");
            run.writer.write(run.capture.wait(ctx, pending)?, log)?;
            run.writer.stop()?;
            progress.finish_and_clear();
            return Err(crate::error::Error::Interrupted {
                signal,
                frame,
                restart: run.restart_file,
                resume: options.resume_command.clone(),
            });
        }
    }
    ctx.wait_idle();
    progress.finish_and_clear();
    run.finish(ctx, scene, &stepper, start)
}

/// A run's open output folder and writer, and what an earlier piece of it left.
struct OpenRun {
    out: PathBuf,
    restart_file: PathBuf,
    folder: OutputFolder,
    resumed: Option<Restart>,
    fingerprints: Fingerprints,
    /// The frames of this run so far, earlier pieces' included.
    frame_log: Vec<serde_json::Value>,
    /// The wall time of earlier pieces.
    earlier: Duration,
    capture: FrameCapture,
    writer: OutputWriter,
}

impl OpenRun {
    /// Claims the output folder, takes up the restart file when resuming, and starts the writer.
    fn open(
        ctx: &GpuContext,
        scene: &Scene,
        options: &RunOptions,
        stepper: &mut FrameStepper,
    ) -> Result<Self> {
        let out = options.out_dir.clone();
        let restart_file = restart_path(&out);
        let fingerprints = fingerprints(scene, options.outputs, &stepper.sim);
        let mut folder = OutputFolder::claim(&out, options.takeover)?;
        let resumed = match options.takeover {
            Takeover::Resume => Some(Restart::read(&restart_file, fingerprints)?),
            Takeover::Fresh | Takeover::Overwrite => None,
        };
        let mut frame_log = Vec::new();
        let mut earlier = Duration::ZERO;
        if let Some(restart) = &resumed {
            let gif = restart.sinks.gif_partial.as_deref();
            folder.remove_stale_partials(gif.as_slice())?;
            stepper.resume(ctx, restart)?;
            frame_log = restart.frame_log.clone();
            earlier = Duration::from_secs_f64(restart.elapsed_s);
        }
        let sinks = OutputSinks::open(
            scene,
            options.outputs,
            &out,
            resumed.as_ref().map(|r| &r.sinks),
        )?;
        let writer = OutputWriter::start(
            sinks,
            RestartTarget {
                path: restart_file.clone(),
                resume_command: options.resume_command.clone(),
                last_frame: resumed.as_ref().map(|r| r.frame),
            },
        );
        Ok(Self {
            out,
            restart_file,
            folder,
            resumed,
            fingerprints,
            frame_log,
            earlier,
            capture: FrameCapture::new(ctx, scene, options.outputs),
            writer,
        })
    }

    /// What a restart file written after this frame holds besides the state.
    fn restart_log(&self, stepper: &FrameStepper, start: Instant) -> RestartLog {
        RestartLog {
            fingerprints: self.fingerprints,
            elapsed_s: (self.earlier + start.elapsed()).as_secs_f64(),
            retries: stepper.retries,
            guard_events: stepper.guard_events,
            frame_log: self.frame_log.clone(),
            probe_rows: stepper
                .probe_log
                .as_ref()
                .map_or_else(Vec::new, |log| log.rows.clone()),
        }
    }

    /// The error a run ends with when a frame fails: every queued frame is written first (its
    /// restart file with it); a frame given up for a stop names the restart file to go on from.
    fn failed(
        mut self,
        ctx: &GpuContext,
        stepper: &FrameStepper,
        options: &RunOptions,
        error: crate::error::Error,
    ) -> crate::error::Error {
        let written = match self.writer.stop() {
            Ok(written) => written,
            Err(write_error) => return write_error,
        };
        match error {
            crate::error::Error::FrameGivenUp => crate::error::Error::InterruptedDuringFrame {
                signal: interrupt::requested().unwrap_or("SIGINT"),
                frame: stepper.next_frame(),
                restart: written
                    .restart_frame
                    .map(|at| (self.restart_file.clone(), at)),
                resume: options.resume_command.clone(),
            },
            error => stepper::with_last_good_state(ctx, stepper, &self.out, error),
        }
    }

    /// Writes what is left, the probes' table and run.json, removes the earlier run's files
    /// this one did not rewrite and the restart file: the run is whole.
    fn finish(
        self,
        ctx: &GpuContext,
        scene: &Scene,
        stepper: &FrameStepper,
        start: Instant,
    ) -> Result<RunSummary> {
        let out = &self.out;
        let report = self.writer.finish()?;
        let mut files = report.files;
        if let Some(log) = &stepper.probe_log {
            files.extend(log.write(out, &scene.name)?);
        }
        let earlier_removed = self.folder.remove_earlier_outputs(&files, &scene.name)?;
        let elapsed = self.earlier + start.elapsed();
        let mut summary = RunSummary::new(ctx, scene, stepper, elapsed, out, files);
        summary.restart_writes = report.restart_writes;
        summary.restart_time = report.restart_time;
        summary.files_from_earlier_pieces =
            self.resumed.as_ref().map_or(0, |r| r.sinks.files.len());
        summary.earlier_outputs_removed = earlier_removed;
        let text = summary.json(scene, self.frame_log);
        summary
            .files
            .push(crate::export::write_text(&out.join("run.json"), &text)?);
        if self.restart_file.exists() {
            std::fs::remove_file(&self.restart_file).map_err(|e| crate::error::Error::Write {
                path: self.restart_file.clone(),
                message: format!("cannot remove the finished run's restart file: {e}"),
            })?;
        }
        Ok(summary)
    }
}

/// What a resumed run says first: the frame files of earlier pieces that are gone, and where it
/// goes on from.
fn say_resumed(progress: &ProgressBar, restart: &Restart, frames: u32, restart_file: &Path) {
    let missing: Vec<&PathBuf> = restart.sinks.files.iter().filter(|f| !f.exists()).collect();
    if let Some(first) = missing.first() {
        say(
            progress,
            format!(
                "{} file{} of the frames before the restart {} missing (the first: {}); a restart holds only its last frame, so they cannot be rewritten: start again with --overwrite to have every frame",
                missing.len(),
                if missing.len() == 1 { "" } else { "s" },
                if missing.len() == 1 { "is" } else { "are" },
                first.display()
            ),
        );
    }
    say(
        progress,
        format!(
            "resuming after frame {} of {frames} from {}",
            restart.frame,
            restart_file.display()
        ),
    );
}

/// The lines a frame prints as it ends: its steps where they vary, and where the guard moved
/// a particle when walls should hold by themselves.
fn say_frame(
    progress: &ProgressBar,
    scene: &Scene,
    stepper: &FrameStepper,
    frame: u32,
    stats: &crate::sim::FrameStats,
    walls_hold_by_themselves: bool,
) {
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
        say(progress, line);
    }
    if stepper.frame_removed > 0 {
        let left = stepper.frame_removed;
        say(
            progress,
            format!(
                "frame {frame}: {left} particle{} left the domain and {} removed ({} in all)",
                if left == 1 { "" } else { "s" },
                if left == 1 { "was" } else { "were" },
                stepper.removed
            ),
        );
    }
    if let Some(first) = stepper
        .frame_lowest_guarded
        .filter(|_| walls_hold_by_themselves)
    {
        let [x, y, z] = first.position;
        let moved = stepper.frame_guard_events;
        say(
            progress,
            format!(
                "frame {frame}: the guard moved {moved} particle{} (the lowest id, {}, is now at ({x:.4}, {y:.4}, {z:.4}) m, {:.2} m/s)",
                if moved == 1 { "" } else { "s" },
                first.id,
                first.speed
            ),
        );
    }
}

/// The frame's entry in run.json's per-frame log.
fn frame_entry(
    stepper: &FrameStepper,
    frame: u32,
    stats: &crate::sim::FrameStats,
) -> serde_json::Value {
    let sim = &stepper.sim;
    serde_json::json!({
        "frame": frame,
        "time_s": sim.simulated_time(),
        "steps": stats.steps,
        "dt_min_s": stats.dt_min,
        "dt_max_s": stats.dt_max,
        "guard_events": stepper.frame_guard_events,
        "removed_particles": stepper.removed,
        "lowest_guarded": stepper.frame_lowest_guarded,
        "dfsph": stats.dfsph,
        "dfsph_steps": sim.dfsph_frame_log().map(|log| log.steps),
    })
}
