//! Frame by frame under the watchdog: retries with a smaller step, or the unstable error with
//! the last good state.

use std::path::Path;

use crate::error::{Error, Result};
use crate::export::vtk;
use crate::gpu::GpuContext;
use crate::run::frame_file;
use crate::scene::Scene;
use crate::sim::{NeighbourSearch, Simulation};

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
    /// Particles removed (they left a domain without walls) in the last frame, and by its end.
    pub frame_removed: u32,
    pub removed: u32,
    /// The particle with the lowest id the guard moved in the last frame, when it moved any.
    pub frame_lowest_guarded: Option<crate::sim::watchdog::GuardedParticle>,
    /// The probes' samples of the accepted frames, when the scene has probes.
    pub probe_log: Option<crate::run::ProbeLog>,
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
            frame_removed: 0,
            removed: 0,
            frame_lowest_guarded: None,
            probe_log: scene.probes.clone().map(crate::run::ProbeLog::new),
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
            let stats = match self.sim.advance_to(ctx, time) {
                Err(Error::FrameGivenUp) => {
                    // Back to the last whole frame, which is what a restart file holds.
                    self.sim.restore_checkpoint(ctx);
                    return Err(Error::FrameGivenUp);
                }
                other => other?,
            };
            let health = self.sim.health(ctx, stats.dt_max)?;
            let Some(problem) = health.problem() else {
                self.frame_guard_events = health.guard_events;
                self.frame_lowest_guarded = health.lowest_guarded;
                self.guard_events += health.guard_events as u64;
                self.frame_removed = health.removed - self.removed;
                self.removed = health.removed;
                self.next_frame += 1;
                let rows = self.sim.take_probe_rows();
                if let Some(log) = &mut self.probe_log {
                    log.rows.extend(rows);
                }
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

    /// Takes up an interrupted run at the frame after its restart file's.
    pub fn resume(
        &mut self,
        ctx: &GpuContext,
        restart: &crate::run::restart::Restart,
    ) -> Result<()> {
        self.sim.restore(ctx, &restart.sim)?;
        self.next_frame = restart.frame + 1;
        self.retries = restart.retries;
        self.guard_events = restart.guard_events;
        self.removed = restart.sim.particles_removed();
        if let Some(log) = &mut self.probe_log {
            log.rows = restart.probe_rows.clone();
        }
        Ok(())
    }

    /// The next frame `advance` steps to.
    pub fn next_frame(&self) -> u32 {
        self.next_frame
    }

    /// Messages about retried frames since the last call.
    pub fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }
}

/// After a failed frame: writes the checkpoint (the frame before it) as VTK into `out` and
/// names it in the error.
pub(crate) fn with_last_good_state(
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
