//! DFSPH warm start: each solve begins from a share of the last step's summed kappa.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::{dfsph_constants, PerSolve};

pub struct DfsphWarmStart {
    passes: PerSolve,
}

impl DfsphWarmStart {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let make = |solve| {
            BoundKernel::new(
                device,
                "dfsph_warm_start",
                &shaders::dfsph_warm_start(spec),
                &[
                    (0, Uniform, &data.params),
                    (1, StorageReadWrite, &data.sorted),
                    (11, StorageReadWrite, &dfsph.kappa),
                    (12, Uniform, &dfsph.settings),
                ],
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
