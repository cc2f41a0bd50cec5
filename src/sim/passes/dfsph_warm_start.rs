//! DFSPH warm start: each solve begins from a share of the last step's summed kappa.

use crate::error::Result;
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, dfsph_constants, shaders, PerSolve};

pub struct DfsphWarmStart {
    passes: PerSolve,
}

impl DfsphWarmStart {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let source = shaders::dfsph_warm_start(spec);
        let make = |solve| {
            passes::kernel(
                device,
                data,
                "dfsph_warm_start",
                &source,
                &dfsph_constants(spec, solve),
            )
        };
        Ok(Self {
            passes: PerSolve::new(make)?,
        })
    }

    pub fn record_in(&self, pass: &mut wgpu::ComputePass<'_>, solve: Solve, args: &wgpu::Buffer) {
        self.passes.record_in(pass, solve, args);
    }
}
