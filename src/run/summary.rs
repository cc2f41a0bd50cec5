//! What a run did: its summary as printed, and as run.json.

use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::gpu::GpuContext;
use crate::run::FrameStepper;
use crate::scene::{BoundaryMethod, Scene};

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
    /// Particles that left a domain without walls and were removed, over the run.
    pub removed: u32,
    /// Whether the clamp is the boundary's own collision (impulse) rather than a guard.
    pub clamp_is_boundary: bool,
    /// DFSPH: frames redone because a solve needed more iterations than were recorded.
    pub dfsph_redone_frames: Option<u32>,
    /// Each probe column over the run (empty without probes).
    pub probes: Vec<crate::run::ProbeColumnSummary>,
    /// Probe samples written.
    pub probe_samples: usize,
    pub out_dir: PathBuf,
    pub files: Vec<PathBuf>,
    /// Restart files this piece of the run wrote, and the time spent on them.
    pub restart_writes: u32,
    pub restart_time: Duration,
    /// Of `files`, those the earlier pieces of a resumed run wrote.
    pub files_from_earlier_pieces: usize,
    /// Files of an earlier run into the folder that this run did not write, removed.
    pub earlier_outputs_removed: usize,
}

impl RunSummary {
    /// The summary of a finished run of `scene`.
    pub fn new(
        ctx: &GpuContext,
        scene: &Scene,
        stepper: &FrameStepper,
        wall_time: Duration,
        out: &Path,
        files: Vec<PathBuf>,
    ) -> Self {
        let sim = &stepper.sim;
        Self {
            adapter: ctx.adapter_summary(),
            particles: sim.particle_count(),
            frames: scene.frame_count(),
            steps: sim.steps_done(),
            simulated_time: sim.simulated_time(),
            wall_time,
            retried_frames: stepper.retries,
            guard_events: stepper.guard_events,
            removed: stepper.removed,
            clamp_is_boundary: matches!(scene.effects.boundary, BoundaryMethod::Impulse(_)),
            dfsph_redone_frames: scene
                .effects
                .pressure
                .dfsph()
                .map(|_| sim.dfsph_redone_frames()),
            probes: stepper
                .probe_log
                .as_ref()
                .map_or_else(Vec::new, |log| log.summaries()),
            probe_samples: stepper.probe_log.as_ref().map_or(0, |log| log.rows.len()),
            out_dir: out.to_path_buf(),
            files,
            restart_writes: 0,
            restart_time: Duration::ZERO,
            files_from_earlier_pieces: 0,
            earlier_outputs_removed: 0,
        }
    }

    /// run.json: the summary, the scene's identity and the per-frame log.
    pub fn json(&self, scene: &Scene, frame_log: Vec<serde_json::Value>) -> String {
        let record = serde_json::json!({
            "scene": scene.source,
            "name": scene.name,
            "adapter": self.adapter,
            "pressure_model": scene.effects.pressure.method(),
            "particles": self.particles,
            "frames": self.frames,
            "steps": self.steps,
            "simulated_time_s": self.simulated_time,
            "wall_time_s": self.wall_time.as_secs_f64(),
            "restart_time_s": self.restart_time.as_secs_f64(),
            "particle_steps_per_second": self.particle_steps_per_second(),
            "retried_frames": self.retried_frames,
            "guard_events": self.guard_events,
            "removed_particles": self.removed,
            "clamp_is_boundary": self.clamp_is_boundary,
            "dfsph_redone_frames": self.dfsph_redone_frames,
            "probe_samples": self.probe_samples,
            "probes": self.probes,
            "frame_log": frame_log,
        });
        serde_json::to_string_pretty(&record).expect("json of plain values")
    }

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
        if self.removed > 0 {
            writeln!(
                f,
                "removed          {} particles (left the domain, which has no walls)",
                self.removed
            )?;
        }
        if self.restart_writes > 0 {
            writeln!(
                f,
                "restart files    {} written, {:.2} s ({:.1}% of the wall time)",
                self.restart_writes,
                self.restart_time.as_secs_f64(),
                100.0 * self.restart_time.as_secs_f64() / self.wall_time.as_secs_f64().max(1e-9)
            )?;
        }
        if let Some(n) = self.dfsph_redone_frames {
            writeln!(
                f,
                "dfsph            {n} frames redone with every iteration recorded"
            )?;
        }
        self.write_probes(f)?;
        self.write_files(f)
    }
}

impl RunSummary {
    /// Each probe column's range, when the scene has probes.
    fn write_probes(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if !self.probes.is_empty() {
            writeln!(
                f,
                "probes           {} samples of {} columns (probes.csv):",
                self.probe_samples,
                self.probes.len()
            )?;
            let show = |v: Option<f32>| v.map_or("NaN".to_string(), |v| format!("{v:.4e}"));
            let at = |t: Option<f32>| t.map_or("-".to_string(), |t| format!("{t:.3} s"));
            for p in &self.probes {
                writeln!(
                    f,
                    "  {:<10} {:<8} {:>9} .. {:>9} {} (largest at {}, first non-zero at {}), last {}",
                    p.column,
                    p.kind,
                    show(p.min),
                    show(p.max),
                    p.unit,
                    at(p.max_time),
                    at(p.first_nonzero_time),
                    show(p.last)
                )?;
            }
        }
        Ok(())
    }

    /// The files written, by kind, and what earlier pieces or runs left.
    fn write_files(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kinds: Vec<String> = ["png", "gif", "vtu", "pvd", "ply", "csv"]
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
        )?;
        if self.files_from_earlier_pieces > 0 {
            write!(
                f,
                " ({} by this piece of the run, {} before the restart)",
                self.files
                    .len()
                    .saturating_sub(self.files_from_earlier_pieces),
                self.files_from_earlier_pieces
            )?;
        }
        if self.earlier_outputs_removed > 0 {
            write!(
            f,
            "\nearlier outputs  {} files of an earlier run that this one did not write, removed",
            self.earlier_outputs_removed
        )?;
        }
        Ok(())
    }
}
