//! DFSPH iteration, step 1: predicted compression, kappa, and the solve's summed residual.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::{boundary_bindings, dfsph_constants, dfsph_rate_shader, PerSolve};

pub struct DfsphSource {
    passes: PerSolve,
}

impl DfsphSource {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let make = |solve| {
            let mut entries = vec![
                (0, Uniform, &data.params),
                (1, StorageRead, &data.sorted),
                (2, StorageRead, &data.cell_start),
                (3, StorageRead, &data.cell_count),
                (5, StorageReadWrite, &dfsph.log),
                (10, StorageRead, &dfsph.factor),
                (11, StorageReadWrite, &dfsph.kappa),
                (12, Uniform, &dfsph.settings),
            ];
            if let Some(a) = &data.adaptive {
                entries.push((4, StorageRead, &a.clock));
            }
            entries.extend(boundary_bindings(data));
            BoundKernel::new(
                device,
                "dfsph_source",
                &dfsph_rate_shader(include_str!("../../../shaders/dfsph_source.wgsl"), spec),
                &entries,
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
