//! After the sort: the sorted positions and velocities into the neighbour textures that density
//! and forces gather neighbours from (`SimData::neighbour_textures`).

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::passes::{self, shaders};

pub struct NeighbourTextures {
    pass: BoundKernel,
}

impl NeighbourTextures {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Result<Self> {
        let source = shaders::neighbour_textures_pass();
        let pass = passes::kernel(device, data, "neighbour_textures", &source, &[])?;
        Ok(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
