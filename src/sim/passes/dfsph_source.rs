//! DFSPH iteration, step 1: predicted compression, kappa, and the solve's summed residual.

use crate::error::Result;
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, dfsph_constants, shaders, PerSolve};

pub struct DfsphSource {
    passes: PerSolve,
}

impl DfsphSource {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let source = shaders::dfsph_source(spec);
        let make = |solve| {
            passes::kernel(
                device,
                data,
                "dfsph_source",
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
