//! Dummy-particle walls: each wall particle's pressure, density and velocity extrapolated from
//! the fluid around it (Adami et al. 2012), after density and before the forces read them; the
//! fluid's state gathered from the neighbour textures.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, shaders};

pub struct WallPressure {
    pass: BoundKernel,
    wall_particles: u32,
}

impl WallPressure {
    /// None unless the scene's walls are dummy particles.
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let source = shaders::wall_pressure(spec);
        let pass = passes::kernel(
            device,
            data,
            "wall_pressure",
            &source,
            &[("EOS", spec.eos as f64)],
        )?;
        Ok(Self {
            pass,
            wall_particles: data.boundary.as_ref().map_or(0, |b| b.sample_count),
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.pass.dispatch(encoder, self.wall_particles);
    }
}
