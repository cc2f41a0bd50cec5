//! DFSPH warm start: each solve begins from a share of the last step's summed kappa.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{dfsph_constants, PerSolve};

pub struct DfsphWarmStart {
    passes: PerSolve,
}

impl DfsphWarmStart {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let make = |solve| {
            BoundKernel::with_views(
                device,
                "dfsph_warm_start",
                &shaders::dfsph_warm_start(spec),
                &[
                    (Slot::Params, Uniform, &data.params),
                    (Slot::Sorted, StorageReadWrite, &data.sorted),
                    (Slot::DfsphKappa, StorageReadWrite, &dfsph.kappa),
                    (Slot::DfsphSettings, Uniform, &dfsph.settings),
                ],
                &crate::sim::passes::boundary_views(data),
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
