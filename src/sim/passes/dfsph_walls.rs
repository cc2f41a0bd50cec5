//! DFSPH's walls with their own pressure: each wall particle's density and factor once a step
//! (`DfsphWallFactor`, recorded with dfsph_factor), and its stiffness in every iteration of both
//! solves (`DfsphWallSource`, after dfsph_source, restarted at each solve's start), which
//! dfsph_correct then applies to the fluid.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, dfsph_constants, shaders};

/// dfsph_walls.wgsl at one `WALL_STAGE` for one solve, and how many wall particles it covers;
/// None unless the scene's DFSPH walls hold their own pressure.
fn wall_kernel(
    device: &wgpu::Device,
    data: &SimData,
    spec: Specialisation,
    solve: Solve,
    stage: u32,
) -> Result<Option<(BoundKernel, u32)>> {
    let Some(boundary) = data.boundary.as_ref().filter(|b| b.dfsph_walls.is_some()) else {
        return Ok(None);
    };
    let mut constants = dfsph_constants(spec, solve);
    constants.push(("WALL_STAGE", stage as f64));
    let source = shaders::dfsph_walls(spec);
    let kernel = passes::kernel(device, data, "dfsph_walls", &source, &constants)?;
    Ok(Some((kernel, boundary.sample_count)))
}

/// Each wall particle's density and factor, once a step.
pub struct DfsphWallFactor {
    pass: BoundKernel,
    wall_particles: u32,
}

impl DfsphWallFactor {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
    ) -> Result<Option<Self>> {
        let built = wall_kernel(device, data, spec, Solve::Density, 0)?;
        Ok(built.map(|(pass, wall_particles)| Self {
            pass,
            wall_particles,
        }))
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.pass.dispatch(encoder, self.wall_particles);
    }
}

/// Where the walls' indirect arguments lie in the solver's dispatch buffer (dfsph_check.wgsl).
pub const WALL_DISPATCH_OFFSET: u64 = 16;

/// Each wall particle's stiffness for an iteration of either solve, and its restart.
pub struct DfsphWallSource {
    passes: [BoundKernel; 2],
    restart: BoundKernel,
    wall_particles: u32,
}

impl DfsphWallSource {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
    ) -> Result<Option<Self>> {
        let stage = |solve, stage| wall_kernel(device, data, spec, solve, stage);
        let (Some((divergence, wall_particles)), Some((density, _)), Some((restart, _))) = (
            stage(Solve::Divergence, 1)?,
            stage(Solve::Density, 1)?,
            stage(Solve::Density, 2)?,
        ) else {
            return Ok(None);
        };
        Ok(Some(Self {
            passes: [divergence, density],
            restart,
            wall_particles,
        }))
    }

    /// The walls' stiffness and sum back to zero before a solve's warm start is applied: both
    /// solves share them, and the other solve's last stiffness must not push again.
    pub fn record_restart_in(&self, pass: &mut wgpu::ComputePass<'_>) {
        self.restart.dispatch_in(
            pass,
            crate::gpu::dispatch_size(self.wall_particles, crate::gpu::WORKGROUP_SIZE),
        );
    }

    /// An iteration's dispatch, indirect: the convergence check zeroes its workgroups at
    /// `WALL_DISPATCH_OFFSET` in `args` once the solve is done.
    pub fn record_in(&self, pass: &mut wgpu::ComputePass<'_>, solve: Solve, args: &wgpu::Buffer) {
        self.passes[solve as usize].dispatch_indirect_at_in(pass, args, WALL_DISPATCH_OFFSET);
    }
}
