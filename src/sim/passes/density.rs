//! Density (W_poly6 + pseudo wall particle) and pressure from the equation of state.

use crate::gpu::{Binding, Kernel};
use crate::scene::EquationOfState;
use crate::sim::data::SimData;
use crate::sim::params::SimParams;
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
        eos: EquationOfState,
        search: NeighbourSearch,
    ) -> Self {
        use Binding::*;
        let kernel = Kernel::new(
            device,
            "density",
            &neighbour_source(include_str!("../../../shaders/density.wgsl")),
            &[Uniform, StorageReadWrite, StorageRead, StorageRead],
            &[
                ("EOS", SimParams::eos_constant(eos)),
                ("ALL_PAIRS", search.all_pairs_constant()),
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
