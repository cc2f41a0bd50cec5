//! DFSPH's walls with their own pressure: each wall particle's density and factor once a step
//! (`DfsphWallFactor`, recorded with dfsph_factor), and its stiffness in every iteration of both
//! solves (`DfsphWallSource`, after dfsph_source, restarted at each solve's start), which
//! dfsph_correct then applies to the fluid.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{dfsph_constants, neighbour_bindings};

/// dfsph_walls.wgsl at one `WALL_STAGE` for one solve, and how many wall particles it covers;
/// None unless the scene's DFSPH walls hold their own pressure.
fn wall_kernel(
    device: &wgpu::Device,
    data: &SimData,
    spec: Specialisation,
    solve: Solve,
    stage: u32,
) -> Option<(BoundKernel, u32)> {
    use Binding::*;
    let dfsph = data.dfsph.as_ref()?;
    let boundary = data.boundary.as_ref()?;
    let walls = boundary.dfsph_walls.as_ref()?;
    let mut entries = neighbour_bindings(data, StorageRead);
    entries.push((Slot::DfsphLog, StorageReadWrite, &dfsph.log));
    entries.push((Slot::DfsphWalls, StorageReadWrite, walls));
    let [wall_fluid, _] = boundary.dfsph_wall_lists.as_ref()?;
    entries.push((Slot::DfsphWallFluid, StorageReadWrite, wall_fluid));
    entries.push((Slot::DfsphSettings, Uniform, &dfsph.settings));
    if let Some(a) = &data.adaptive {
        entries.push((Slot::Clock, StorageRead, &a.clock));
    }
    let mut constants = dfsph_constants(spec, solve);
    constants.push(("WALL_STAGE", stage as f64));
    let kernel = BoundKernel::with_views(
        device,
        "dfsph_walls",
        &shaders::dfsph_walls(spec),
        &entries,
        &crate::sim::passes::positions_and_boundary_views(data),
        &constants,
    );
    Some((kernel, boundary.sample_count))
}

/// Each wall particle's density and factor, once a step.
pub struct DfsphWallFactor {
    pass: BoundKernel,
    wall_particles: u32,
}

impl DfsphWallFactor {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        let (pass, wall_particles) = wall_kernel(device, data, spec, Solve::Density, 0)?;
        Some(Self {
            pass,
            wall_particles,
        })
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
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        let (divergence, wall_particles) = wall_kernel(device, data, spec, Solve::Divergence, 1)?;
        let (density, _) = wall_kernel(device, data, spec, Solve::Density, 1)?;
        let (restart, _) = wall_kernel(device, data, spec, Solve::Density, 2)?;
        Some(Self {
            passes: [divergence, density],
            restart,
            wall_particles,
        })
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
