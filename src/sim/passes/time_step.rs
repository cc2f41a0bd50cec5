//! Adaptive time step, step 2: the CFL step, clipped to the next output frame, on the GPU clock.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::passes::{self, shaders};

pub struct TimeStep {
    pass: BoundKernel,
}

impl TimeStep {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Result<Self> {
        let pass = passes::kernel(device, data, "time_step", &shaders::time_step(), &[])?;
        Ok(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.pass
            .kernel
            .dispatch(encoder, &self.pass.bind_group, 1, 1);
    }
}
