//! Counting sort step 3: scatter each particle to its cell's start plus its rank.

use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;

pub struct Reorder {
    pass: BoundKernel,
}

impl Reorder {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Self {
        use Binding::*;
        let kernel = Kernel::new(
            device,
            "reorder",
            &shaders::reorder(),
            &[
                Uniform,
                StorageRead,
                StorageRead,
                StorageRead,
                StorageRead,
                StorageReadWrite,
            ],
            &[],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &data.params,
                &data.particles,
                &data.cell_start,
                &data.particle_cell,
                &data.particle_rank,
                &data.sorted,
            ],
        );
        Self {
            pass: BoundKernel { kernel, bind_group },
        }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
