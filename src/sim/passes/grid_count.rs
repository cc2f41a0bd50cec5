//! Counting sort step 1: bin each particle into its cell with an atomic add.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::passes::{self, shaders};

pub struct GridCount {
    pass: BoundKernel,
}

impl GridCount {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Result<Self> {
        let pass = passes::kernel(device, data, "grid_count", &shaders::grid_count(), &[])?;
        Ok(Self { pass })
    }

    /// Clears the per-cell counts, then counts.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, data: &SimData, particles: u32) {
        encoder.clear_buffer(&data.cell_count, 0, None);
        self.pass.dispatch(encoder, particles);
    }
}
