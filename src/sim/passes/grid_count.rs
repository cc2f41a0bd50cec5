//! Counting sort step 1: bin each particle into its cell with an atomic add.

use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;

pub struct GridCount {
    pass: BoundKernel,
}

impl GridCount {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Self {
        use Binding::*;
        let kernel = Kernel::new(
            device,
            "grid_count",
            &shaders::grid_count(),
            &[
                Uniform,
                StorageRead,
                StorageReadWrite,
                StorageReadWrite,
                StorageReadWrite,
            ],
            &[],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &data.params,
                &data.particles,
                &data.cell_count,
                &data.particle_cell,
                &data.particle_rank,
            ],
        );
        Self {
            pass: BoundKernel { kernel, bind_group },
        }
    }

    /// Clears the per-cell counts, then counts.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, data: &SimData, particles: u32) {
        encoder.clear_buffer(&data.cell_count, 0, None);
        self.pass.dispatch(encoder, particles);
    }
}
