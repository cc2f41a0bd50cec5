//! Counting sort step 4 (for deterministic runs): order each cell's particles by id, then write
//! them into the neighbour textures (`SimData::neighbour_textures`), the `NeighbourTextures`
//! pass's work where the cells are not ordered.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::passes::{self, shaders};

pub struct SortCells {
    pass: BoundKernel,
}

impl SortCells {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Result<Self> {
        let pass = passes::kernel(device, data, "sort_cells", &shaders::sort_cells(), &[])?;
        Ok(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, cells: u32) {
        self.pass.dispatch(encoder, cells);
    }
}
