//! DFSPH iteration, step 2: the velocity correction of the current kappa field.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{
    correction_binding, dfsph_constants, neighbour_bindings, step_neighbour_bindings, PerSolve,
};

pub struct DfsphCorrect {
    passes: PerSolve,
}

impl DfsphCorrect {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let make = |solve| {
            let mut entries = neighbour_bindings(data, StorageReadWrite);
            entries.push((Slot::DfsphKappa, StorageRead, &dfsph.kappa));
            entries.extend(step_neighbour_bindings(data, StorageRead));
            entries.push((
                Slot::DfsphStaticGradients,
                StorageRead,
                &dfsph.static_gradients,
            ));
            entries.extend(correction_binding(data));
            if let Some(walls) = data.boundary.as_ref().and_then(|b| b.dfsph_walls.as_ref()) {
                entries.push((Slot::DfsphWalls, StorageRead, walls));
            }
            if let Some([_, fluid_walls]) = data
                .boundary
                .as_ref()
                .and_then(|b| b.dfsph_wall_lists.as_ref())
            {
                entries.push((Slot::DfsphFluidWalls, StorageRead, fluid_walls));
            }
            if let Some(a) = &data.adaptive {
                entries.push((Slot::Clock, StorageRead, &a.clock));
            }
            BoundKernel::with_views(
                device,
                "dfsph_correct",
                &shaders::dfsph_correct(spec),
                &entries,
                &crate::sim::passes::positions_and_boundary_views(data),
                &dfsph_constants(spec, solve),
            )
        };
        Some(Self {
            passes: PerSolve::new(make),
        })
    }

    pub fn record_in(&self, pass: &mut wgpu::ComputePass<'_>, solve: Solve, args: &wgpu::Buffer) {
        self.passes.record_in(pass, solve, args);
    }
}
