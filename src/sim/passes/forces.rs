//! Pressure force, the viscosity method and the boundary particles' forces into a per-particle
//! acceleration; in adaptive runs also the largest speed and acceleration for the time step.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{correction_binding, neighbour_bindings, step_neighbour_bindings};
use crate::sim::NeighbourSearch;

pub struct Forces {
    pass: BoundKernel,
    /// The adaptive step's statistics, cleared before each dispatch.
    stats: Option<wgpu::Buffer>,
}

impl Forces {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        search: NeighbourSearch,
    ) -> Self {
        use Binding::*;
        let mut entries = neighbour_bindings(data, StorageRead);
        entries.push((Slot::Acceleration, StorageReadWrite, &data.acceleration));
        entries.extend(step_neighbour_bindings(data, StorageRead));
        if let Some(normals) = &data.normals {
            entries.push((Slot::Normals, StorageRead, normals));
        }
        entries.extend(correction_binding(data));
        if let Some(wall_state) = data.boundary.as_ref().and_then(|b| b.wall_state.as_ref()) {
            entries.push((Slot::WallState, StorageRead, wall_state));
        }
        // The composer adds the maxima (variants/step_stats_max.wgsl) exactly when the step is
        // adaptive.
        let stats = spec
            .adaptive
            .then(|| data.adaptive.as_ref().map(|a| &a.stats))
            .flatten();
        if let Some(stats) = stats {
            entries.push((Slot::Stats, StorageReadWrite, stats));
        }
        let textures = &data.neighbour_textures;
        let mut views = vec![
            (Slot::NeighbourPositions, Texture, &textures.positions),
            (Slot::NeighbourVelocities, Texture, &textures.velocities),
            (Slot::NeighbourPressures, Texture, &textures.pressures),
        ];
        views.extend(crate::sim::passes::boundary_views(data));
        let pass = BoundKernel::with_views(
            device,
            "forces",
            &shaders::forces(spec),
            &entries,
            &views,
            &[
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("VISCOSITY", spec.viscosity as f64),
                ("PRESSURE_FORM", spec.pressure_form as f64),
            ],
        );
        Self {
            pass,
            stats: stats.cloned(),
        }
    }

    /// Clears the step statistics (adaptive runs), then sums.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        if let Some(stats) = &self.stats {
            encoder.clear_buffer(stats, 0, None);
        }
        self.pass.dispatch(encoder, particles);
    }
}
