//! DFSPH's walls with their own pressure: each wall particle's density and factor once a step
//! (after dfsph_factor), and its stiffness in every iteration of both solves (after
//! dfsph_source), which dfsph_correct then applies to the fluid.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{dfsph_constants, neighbour_bindings};

pub struct DfsphWalls {
    factor: BoundKernel,
    source: [BoundKernel; 2],
    wall_particles: u32,
}

impl DfsphWalls {
    /// None unless the scene's DFSPH walls hold their own pressure.
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let boundary = data.boundary.as_ref()?;
        let walls = boundary.dfsph_walls.as_ref()?;
        let make = |solve: Solve, stage: u32| {
            let mut entries = neighbour_bindings(data, StorageRead);
            entries.push((Slot::DfsphLog, StorageReadWrite, &dfsph.log));
            entries.push((Slot::DfsphWalls, StorageReadWrite, walls));
            entries.push((Slot::DfsphSettings, Uniform, &dfsph.settings));
            if let Some(a) = &data.adaptive {
                entries.push((Slot::Clock, StorageRead, &a.clock));
            }
            let mut constants = dfsph_constants(spec, solve);
            constants.push(("WALL_STAGE", stage as f64));
            BoundKernel::new(
                device,
                "dfsph_walls",
                &shaders::dfsph_walls(spec),
                &entries,
                &constants,
            )
        };
        Some(Self {
            factor: make(Solve::Density, 0),
            source: [make(Solve::Divergence, 1), make(Solve::Density, 1)],
            wall_particles: boundary.sample_count,
        })
    }

    /// Each wall particle's density and factor, once a step after dfsph_factor.
    pub fn record_factor(&self, encoder: &mut wgpu::CommandEncoder) {
        self.factor.dispatch(encoder, self.wall_particles);
    }

    /// Each wall particle's stiffness for this iteration of `solve`, after dfsph_source.
    pub fn record_source_in(&self, pass: &mut wgpu::ComputePass<'_>, solve: Solve) {
        self.source[solve as usize].dispatch_in(
            pass,
            crate::gpu::dispatch_size(self.wall_particles, crate::gpu::WORKGROUP_SIZE),
        );
    }
}
