//! DFSPH factor alpha_i of each sorted particle, from its fluid and static neighbours.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{
    correction_binding, dfsph_constants, neighbour_bindings, step_neighbour_bindings,
};

pub struct DfsphFactor {
    pass: BoundKernel,
    walls: Option<crate::sim::passes::dfsph_walls::DfsphWallFactor>,
}

impl DfsphFactor {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let mut entries = neighbour_bindings(data, StorageRead);
        entries.push((Slot::DfsphFactor, StorageReadWrite, &dfsph.factor));
        entries.extend(step_neighbour_bindings(data, StorageRead));
        entries.push((
            Slot::DfsphStaticGradients,
            StorageReadWrite,
            &dfsph.static_gradients,
        ));
        entries.extend(correction_binding(data));
        if let Some([_, fluid_walls]) = data
            .boundary
            .as_ref()
            .and_then(|b| b.dfsph_wall_lists.as_ref())
        {
            entries.push((Slot::DfsphFluidWalls, StorageReadWrite, fluid_walls));
        }
        let pass = BoundKernel::with_views(
            device,
            "dfsph_factor",
            &shaders::dfsph_factor(spec),
            &entries,
            &crate::sim::passes::positions_and_boundary_views(data),
            &dfsph_constants(spec, Solve::Density),
        );
        let walls = crate::sim::passes::dfsph_walls::DfsphWallFactor::new(device, data, spec);
        Some(Self { pass, walls })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
        if let Some(walls) = &self.walls {
            walls.record(encoder);
        }
    }
}
