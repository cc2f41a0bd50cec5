//! Gravity, symplectic Euler, the periodic wrap and the box clamp (the impulse boundary's
//! collision, or the particle walls' counted guard); writes the next state and, with the grid
//! search, counts it into its cells for the next step's sort.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{self, shaders};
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
    ) -> Result<Self> {
        let source = shaders::integrate(spec, search == NeighbourSearch::Grid);
        let pass = passes::kernel(
            device,
            data,
            "integrate",
            &source,
            &[
                ("GRAVITY", spec.gravity as u32 as f64),
                ("ADAPTIVE", spec.adaptive as u32 as f64),
                ("DAMPING", spec.damping as u32 as f64),
                ("VELOCITY_ADVANCED", spec.dfsph as u32 as f64),
            ],
        )?;
        // The counts are cleared exactly when the composed shader counts into them.
        let counts_cells = pass.binds(Slot::CellCount.number());
        Ok(Self {
            pass,
            cell_count: counts_cells.then(|| data.cell_count.clone()),
        })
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
