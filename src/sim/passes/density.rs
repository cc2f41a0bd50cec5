//! Density (W_poly6, plus the boundary's share: pseudo wall particle or boundary particles) and
//! pressure from the equation of state.

use crate::gpu::{Binding, BoundKernel};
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
        let mut entries = vec![
            (0, Uniform, &data.params),
            (1, StorageReadWrite, &data.sorted),
            (2, StorageRead, &data.cell_start),
            (3, StorageRead, &data.cell_count),
        ];
        entries.extend(boundary_bindings(data));
        let pass = BoundKernel::new(
            device,
            "density",
            &boundary_source(
                include_str!("../../../shaders/density.wgsl"),
                spec.boundary_particles,
            ),
            &entries,
            &[
                ("EOS", spec.eos as f64),
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("WALL_DENSITY", spec.wall_density as u32 as f64),
            ],
        );
        Self { pass }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
