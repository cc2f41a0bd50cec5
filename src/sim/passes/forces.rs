//! Pressure and viscosity forces into a per-particle acceleration.

use crate::gpu::{Binding, Kernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::neighbour_source;
use crate::sim::NeighbourSearch;

pub struct Forces {
    kernel: Kernel,
    bind_group: wgpu::BindGroup,
}

impl Forces {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        search: NeighbourSearch,
    ) -> Self {
        use Binding::*;
        let kernel = Kernel::new(
            device,
            "forces",
            &neighbour_source(include_str!("../../../shaders/forces.wgsl")),
            &[
                Uniform,
                StorageRead,
                StorageRead,
                StorageRead,
                StorageReadWrite,
            ],
            &[
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("VISCOSITY", spec.viscosity as f64),
            ],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &data.params,
                &data.sorted,
                &data.cell_start,
                &data.cell_count,
                &data.acceleration,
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
