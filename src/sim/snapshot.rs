//! The simulation's whole carried-over state, captured for a restart file and written back to
//! resume from it: what a step reads that an earlier step wrote (the particles, with DFSPH's
//! warm-start kappas in them; the probes' state), the constants as the watchdog may have
//! tightened them, the adaptive clock and the step count.

use crate::error::{Error, Result};
use crate::gpu::GpuContext;
use crate::sim::{params, Simulation};

/// The state between two frames, as bytes and plain values.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSnapshot {
    pub steps_done: u64,
    pub clock: Option<params::Clock>,
    pub params: params::SimParams,
    /// The particle buffer (its whole size, padding included).
    pub particles: Vec<u8>,
    /// The probe pass's state, when the scene has probes.
    pub probe_state: Option<Vec<u8>>,
    /// DFSPH: the iterations recorded per step for the next frame, and the frames redone.
    pub dfsph: Option<([u32; 2], u32)>,
}

impl SimSnapshot {
    /// How many of the snapshot's particles have been removed (left a domain without walls).
    pub fn particles_removed(&self) -> u32 {
        let count = self.params.particle_count as usize;
        let particles: Vec<params::Particle> = bytemuck::pod_collect_to_vec(&self.particles);
        particles
            .iter()
            .take(count)
            .filter(|p| p.is_removed())
            .count() as u32
    }
}

impl Simulation {
    /// The part of the state the host holds; the buffers' bytes (`particle_buffer`,
    /// `probe_state_buffer`) left empty for the caller to read back.
    pub fn host_state(&self) -> SimSnapshot {
        SimSnapshot {
            steps_done: self.steps_done,
            clock: self.clock,
            params: self.params,
            particles: Vec::new(),
            probe_state: None,
            dfsph: self
                .dfsph
                .as_ref()
                .map(|d| (d.recorded_iterations(), d.redone_frames())),
        }
    }

    /// The probe pass's state buffer, when the scene has probes.
    pub fn probe_state_buffer(&self) -> Option<&wgpu::Buffer> {
        self.data.probes.as_ref().map(|p| &p.state)
    }

    /// Writes a snapshot of this scene's simulation back; refuses one whose buffers do not
    /// match this simulation's.
    pub fn restore(&mut self, ctx: &GpuContext, snapshot: &SimSnapshot) -> Result<()> {
        let mismatch = |what: &str, got: usize, want: u64| {
            Error::Internal(format!(
                "the restart state's {what} has {got} bytes where this simulation has {want}"
            ))
        };
        if snapshot.particles.len() as u64 != self.data.particles.size() {
            return Err(mismatch(
                "particle buffer",
                snapshot.particles.len(),
                self.data.particles.size(),
            ));
        }
        match (&snapshot.probe_state, &self.data.probes) {
            (Some(state), Some(p)) if state.len() as u64 == p.state.size() => {
                ctx.queue.write_buffer(&p.state, 0, state);
            }
            (None, None) => {}
            (state, probes) => {
                return Err(mismatch(
                    "probe state",
                    state.as_ref().map_or(0, Vec::len),
                    probes.as_ref().map_or(0, |p| p.state.size()),
                ))
            }
        }
        if snapshot.clock.is_some() != self.data.adaptive.is_some()
            || snapshot.dfsph.is_some() != self.dfsph.is_some()
        {
            return Err(Error::Internal(
                "the restart state's time step or solver differs from this simulation's".into(),
            ));
        }
        ctx.queue
            .write_buffer(&self.data.particles, 0, &snapshot.particles);
        self.params = snapshot.params;
        ctx.queue
            .write_buffer(&self.data.params, 0, bytemuck::bytes_of(&self.params));
        self.steps_done = snapshot.steps_done;
        self.clock = snapshot.clock;
        if let (Some(clock), Some(adaptive)) = (snapshot.clock, &self.data.adaptive) {
            ctx.queue
                .write_buffer(&adaptive.clock, 0, bytemuck::bytes_of(&clock));
        }
        if let (Some((recorded, redone)), Some(solver)) = (snapshot.dfsph, &self.dfsph) {
            solver.resume_from(recorded, redone);
        }
        self.saved = None;
        ctx.wait_idle();
        Ok(())
    }
}
