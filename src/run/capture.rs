//! The GPU side of a frame's outputs: the render and the copies of the state to the host,
//! recorded and submitted as soon as the frame is accepted, and waited for only after the next
//! frame's steps are on their way (double-buffered read-back). What comes back goes to the
//! output writer's thread.

use crate::error::Result;
use crate::gpu::{GpuContext, PendingRead};
use crate::render::Renderer;
use crate::scene::{Outputs, Scene};
use crate::sim::params::Particle;
use crate::sim::snapshot::SimSnapshot;
use crate::sim::Simulation;

/// Records each frame's read-backs.
pub struct FrameCapture {
    renderer: Option<Renderer>,
    wants_particles: bool,
    frame_rate: f32,
}

/// One frame's read-backs in flight, with what the host knew of it when they were recorded.
pub struct PendingFrame {
    pub frame: u32,
    pub time: f64,
    particle_count: u32,
    image: Option<PendingRead>,
    particles: Option<PendingRead>,
    probe_state: Option<PendingRead>,
    /// For a restart file: the host's part of the state at this frame.
    state: Option<SimSnapshot>,
}

/// One frame's outputs as the host has them.
pub struct CapturedFrame {
    pub frame: u32,
    pub time: f64,
    /// The rendered frame, tight RGBA8 rows.
    pub rgba: Option<Vec<u8>>,
    /// The particles (for VTK, PLY and surface meshes).
    pub particles: Option<Vec<Particle>>,
    /// The whole simulation state, when a restart file is due at this frame.
    pub state: Option<SimSnapshot>,
}

impl FrameCapture {
    pub fn new(ctx: &GpuContext, scene: &Scene, outputs: Outputs) -> Self {
        Self {
            renderer: outputs.any_image().then(|| Renderer::new(ctx, scene)),
            wants_particles: outputs.vtk || outputs.ply || outputs.surface,
            frame_rate: scene.frame_rate,
        }
    }

    /// Records and submits frame `frame`'s render and copies; with `with_state`, the whole
    /// state for a restart file too.
    pub fn record(
        &self,
        ctx: &GpuContext,
        sim: &Simulation,
        frame: u32,
        with_state: bool,
    ) -> PendingFrame {
        let device = &ctx.device;
        let mut encoder = device.create_command_encoder(&Default::default());
        let count = sim.particle_count();
        let image = self.renderer.as_ref().map(|r| {
            let time = frame as f32 / self.frame_rate;
            r.record_at(ctx, &mut encoder, sim.particle_buffer(), count, time)
        });
        let whole = |encoder: &mut wgpu::CommandEncoder, b: &wgpu::Buffer| {
            PendingRead::buffer(device, encoder, b, 0, b.size())
        };
        let particles = (self.wants_particles || with_state)
            .then(|| whole(&mut encoder, sim.particle_buffer()));
        let probe_state = match with_state {
            true => sim.probe_state_buffer().map(|b| whole(&mut encoder, b)),
            false => None,
        };
        let submission = ctx.queue.submit([encoder.finish()]);
        let sent = |read: PendingRead| read.submitted_in(submission.clone());
        PendingFrame {
            frame,
            time: sim.simulated_time(),
            particle_count: count,
            image: image.map(sent),
            particles: particles.map(sent),
            probe_state: probe_state.map(sent),
            state: with_state.then(|| sim.host_state()),
        }
    }

    /// Waits for a frame's copies and finishes its image on the host.
    pub fn wait(&self, ctx: &GpuContext, pending: PendingFrame) -> Result<CapturedFrame> {
        let device = &ctx.device;
        let rgba = match (pending.image, &self.renderer) {
            (Some(read), Some(renderer)) => {
                let mut rgba = read.wait(device)?;
                renderer.overlay(&mut rgba)?;
                Some(rgba)
            }
            _ => None,
        };
        let bytes = pending.particles.map(|r| r.wait(device)).transpose()?;
        let probe_state = pending.probe_state.map(|r| r.wait(device)).transpose()?;
        let particles = match (&bytes, self.wants_particles) {
            (Some(bytes), true) => {
                let mut all: Vec<Particle> = bytemuck::pod_collect_to_vec(bytes);
                all.truncate(pending.particle_count as usize);
                // A removed particle (it left a domain without walls) is in no output.
                all.retain(|p| !p.is_removed());
                Some(all)
            }
            _ => None,
        };
        let state = pending.state.map(|mut state| {
            state.particles = bytes.unwrap_or_default();
            state.probe_state = probe_state;
            state
        });
        Ok(CapturedFrame {
            frame: pending.frame,
            time: pending.time,
            rgba,
            particles,
            state,
        })
    }
}
