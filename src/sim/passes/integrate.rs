//! Gravity, symplectic Euler, the periodic wrap and the box clamp (the impulse boundary's
//! collision, or the particle walls' counted guard); writes the next state and, with the grid
//! search, counts it into its cells for the next step's sort.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::NeighbourSearch;

pub struct Integrate {
    pass: BoundKernel,
    /// The grid's cell counts, cleared before each dispatch and counted by it (grid search).
    cell_count: Option<wgpu::Buffer>,
}

impl Integrate {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        search: NeighbourSearch,
    ) -> Self {
        use Binding::*;
        // Adaptive runs read their step from the clock; fixed ones never bind it.
        let clock = data.adaptive.as_ref().map(|a| &a.clock);
        let counts_cells = search == NeighbourSearch::Grid;
        let source = shaders::integrate(spec, counts_cells);
        let mut entries = vec![
            (Slot::Params, Uniform, &data.params),
            (Slot::Sorted, StorageRead, &data.sorted),
            (Slot::Acceleration, StorageRead, &data.acceleration),
            (Slot::Particles, StorageReadWrite, &data.particles),
        ];
        if let Some(clock) = clock {
            entries.push((Slot::Clock, StorageRead, clock));
        }
        if let Some(obstacles) = &data.obstacles {
            entries.push((Slot::Obstacles, StorageRead, obstacles));
        }
        entries.push((Slot::GuardEvents, StorageReadWrite, &data.guard_events));
        if counts_cells {
            entries.extend([
                (Slot::CellCount, StorageReadWrite, &data.cell_count),
                (Slot::ParticleCell, StorageReadWrite, &data.particle_cell),
                (Slot::ParticleRank, StorageReadWrite, &data.particle_rank),
            ]);
        }
        let pass = BoundKernel::new(
            device,
            "integrate",
            &source,
            &entries,
            &[
                ("GRAVITY", spec.gravity as u32 as f64),
                ("ADAPTIVE", clock.is_some() as u32 as f64),
                ("DAMPING", spec.damping as u32 as f64),
                ("VELOCITY_ADVANCED", spec.dfsph as u32 as f64),
            ],
        );
        Self {
            pass,
            cell_count: counts_cells.then(|| data.cell_count.clone()),
        }
    }

    /// Clears the cell counts (grid search; every pass that reads them this step comes
    /// before), then integrates and counts.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        if let Some(cell_count) = &self.cell_count {
            encoder.clear_buffer(cell_count, 0, None);
        }
        self.pass.dispatch(encoder, particles);
    }
}
