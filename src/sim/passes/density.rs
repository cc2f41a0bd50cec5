//! Density (W_poly6, plus the boundary's share: pseudo wall particle or boundary particles) and
//! pressure from the equation of state.

use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{boundary_bindings, boundary_source};
use crate::sim::NeighbourSearch;

pub struct Density {
    pass: BoundKernel,
}

impl Density {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        search: NeighbourSearch,
    ) -> Self {
        use Binding::*;
        let mut bindings = vec![
            (0, Uniform),
            (1, StorageReadWrite),
            (2, StorageRead),
            (3, StorageRead),
        ];
        let extra = boundary_bindings(data);
        bindings.extend(extra.iter().map(|&(i, _)| (i, StorageRead)));
        let kernel = Kernel::with_bindings(
            device,
            "density",
            &boundary_source(
                include_str!("../../../shaders/density.wgsl"),
                spec.boundary_particles,
            ),
            &bindings,
            &[
                ("EOS", spec.eos as f64),
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("WALL_DENSITY", spec.wall_density as u32 as f64),
            ],
        );
        let mut buffers = vec![
            (0, &data.params),
            (1, &data.sorted),
            (2, &data.cell_start),
            (3, &data.cell_count),
        ];
        buffers.extend(extra);
        let bind_group = kernel.bind_numbered(device, &buffers);
        Self {
            pass: BoundKernel { kernel, bind_group },
        }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
