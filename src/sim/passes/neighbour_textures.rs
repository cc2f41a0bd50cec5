//! After the sort: the sorted positions and velocities into the neighbour textures that density
//! and forces gather neighbours from (`SimData::neighbour_textures`).

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

pub struct NeighbourTextures {
    pass: BoundKernel,
}

impl NeighbourTextures {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Self {
        use Binding::*;
        let pass = BoundKernel::with_views(
            device,
            "neighbour_textures",
            &shaders::neighbour_textures_pass(),
            &[
                (Slot::Params, Uniform, &data.params),
                (Slot::Sorted, StorageRead, &data.sorted),
            ],
            &crate::sim::passes::neighbour_texture_writes(data),
            &[],
        );
        Self { pass }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
