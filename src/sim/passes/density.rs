//! Density (W_poly6 + pseudo wall particle) and pressure from the equation of state.

use crate::gpu::{Binding, Kernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::neighbour_source;
use crate::sim::NeighbourSearch;

pub struct Density {
    kernel: Kernel,
    bind_group: wgpu::BindGroup,
}

impl Density {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        search: NeighbourSearch,
    ) -> Self {
        use Binding::*;
        let kernel = Kernel::new(
            device,
            "density",
            &neighbour_source(include_str!("../../../shaders/density.wgsl")),
            &[Uniform, StorageReadWrite, StorageRead, StorageRead],
            &[
                ("EOS", spec.eos as f64),
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("WALL_DENSITY", spec.wall_density as u32 as f64),
            ],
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
        Self { kernel, bind_group }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.kernel.dispatch(
            encoder,
            &self.bind_group,
            particles,
            crate::gpu::WORKGROUP_SIZE,
        );
    }
}
