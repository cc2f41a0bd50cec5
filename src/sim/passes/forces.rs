//! Pressure force, the viscosity method and the boundary particles' forces into a per-particle
//! acceleration.

use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{boundary_bindings, forces_source};
use crate::sim::NeighbourSearch;

pub struct Forces {
    pass: BoundKernel,
}

impl Forces {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        search: NeighbourSearch,
    ) -> Self {
        use Binding::*;
        let mut bindings = vec![
            (0, Uniform),
            (1, StorageRead),
            (2, StorageRead),
            (3, StorageRead),
            (4, StorageReadWrite),
        ];
        let mut extra = boundary_bindings(data);
        if let Some(normals) = &data.normals {
            extra.push((9, normals));
        }
        bindings.extend(extra.iter().map(|&(i, _)| (i, StorageRead)));
        let kernel = Kernel::with_bindings(
            device,
            "forces",
            &forces_source(
                include_str!("../../../shaders/forces.wgsl"),
                spec.boundary_particles,
                spec.surface_tension,
            ),
            &bindings,
            &[
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("VISCOSITY", spec.viscosity as f64),
                ("PRESSURE_FORM", spec.pressure_form as f64),
            ],
        );
        let mut buffers = vec![
            (0, &data.params),
            (1, &data.sorted),
            (2, &data.cell_start),
            (3, &data.cell_count),
            (4, &data.acceleration),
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
