//! Counting sort step 3: scatter each particle to its cell's start plus its rank.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::passes::{self, shaders};

pub struct Reorder {
    pass: BoundKernel,
}

impl Reorder {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Result<Self> {
        let pass = passes::kernel(device, data, "reorder", &shaders::reorder(), &[])?;
        Ok(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
