//! Counting sort step 4 (for deterministic runs): order each cell's particles by id, then write
//! them into the neighbour textures (`SimData::neighbour_textures`), the `NeighbourTextures`
//! pass's work where the cells are not ordered.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

pub struct SortCells {
    pass: BoundKernel,
}

impl SortCells {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Self {
        use Binding::*;
        let pass = BoundKernel::with_views(
            device,
            "sort_cells",
            &shaders::sort_cells(),
            &[
                (Slot::Params, Uniform, &data.params),
                (Slot::Sorted, StorageReadWrite, &data.sorted),
                (Slot::CellStart, StorageRead, &data.cell_start),
                (Slot::CellCount, StorageRead, &data.cell_count),
            ],
            &crate::sim::passes::neighbour_texture_writes(data),
            &[],
        );
        Self { pass }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, cells: u32) {
        self.pass.dispatch(encoder, cells);
    }
}
