//! Counting sort step 4 (for deterministic runs): order each cell's particles by id.

use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;

pub struct SortCells {
    pass: BoundKernel,
}

impl SortCells {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Self {
        use Binding::*;
        let kernel = Kernel::new(
            device,
            "sort_cells",
            &shaders::sort_cells(),
            &[Uniform, StorageReadWrite, StorageRead, StorageRead],
            &[],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &data.params,
                &data.sorted,
                &data.cell_start,
                &data.cell_count,
            ],
        );
        Self {
            pass: BoundKernel { kernel, bind_group },
        }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, cells: u32) {
        self.pass.dispatch(encoder, cells);
    }
}
