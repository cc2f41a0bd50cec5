//! Pressure force, the viscosity method and the boundary particles' forces into a per-particle
//! acceleration; in adaptive runs also the largest speed and acceleration for the time step.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{self, shaders};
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
    ) -> Result<Self> {
        let pass = passes::kernel(
            device,
            data,
            "forces",
            &shaders::forces(spec),
            &[
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("VISCOSITY", spec.viscosity as f64),
                ("PRESSURE_FORM", spec.pressure_form as f64),
            ],
        )?;
        // The statistics are cleared exactly when the composed shader records them.
        let stats = pass
            .binds(Slot::StepStats.number())
            .then(|| data.adaptive.as_ref().map(|a| a.step_stats.clone()))
            .flatten();
        Ok(Self { pass, stats })
    }

    /// Clears the step statistics (adaptive runs), then sums.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        if let Some(stats) = &self.stats {
            encoder.clear_buffer(stats, 0, None);
        }
        self.pass.dispatch(encoder, particles);
    }
}
