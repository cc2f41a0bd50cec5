//! DFSPH iteration, step 1: predicted compression, kappa, and the solve's summed residual.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{dfsph_constants, neighbour_bindings, step_neighbour_bindings, PerSolve};

pub struct DfsphSource {
    passes: PerSolve,
}

impl DfsphSource {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let make = |solve| {
            let mut entries = neighbour_bindings(data, StorageRead);
            entries.push((Slot::DfsphLog, StorageReadWrite, &dfsph.log));
            entries.push((Slot::DfsphFactor, StorageRead, &dfsph.factor));
            entries.extend(step_neighbour_bindings(data, StorageRead));
            entries.push((
                Slot::DfsphStaticGradients,
                StorageRead,
                &dfsph.static_gradients,
            ));
            entries.push((Slot::DfsphKappa, StorageReadWrite, &dfsph.kappa));
            entries.push((Slot::DfsphSettings, Uniform, &dfsph.settings));
            if let Some(a) = &data.adaptive {
                entries.push((Slot::Clock, StorageRead, &a.clock));
            }
            BoundKernel::with_views(
                device,
                "dfsph_source",
                &shaders::dfsph_source(spec),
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
