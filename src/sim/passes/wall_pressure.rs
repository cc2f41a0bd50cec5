//! Dummy-particle walls: each wall particle's pressure, density and velocity extrapolated from
//! the fluid around it (Adami et al. 2012), after density and before the forces read them; the
//! fluid's state gathered from the neighbour textures.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

pub struct WallPressure {
    pass: BoundKernel,
    wall_particles: u32,
}

impl WallPressure {
    /// None unless the scene's walls are dummy particles.
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let boundary = data.boundary.as_ref()?;
        let wall_state = boundary.wall_state.as_ref()?;
        let source = shaders::wall_pressure(spec);
        let textures = &data.neighbour_textures;
        let pass = BoundKernel::with_views(
            device,
            "wall_pressure",
            &source,
            &[
                (Slot::Params, Uniform, &data.params),
                (Slot::CellStart, StorageRead, &data.cell_start),
                (Slot::CellCount, StorageRead, &data.cell_count),
                (Slot::BoundarySamples, StorageRead, &boundary.samples),
                (Slot::WallState, StorageReadWrite, wall_state),
            ],
            &[
                (Slot::NeighbourPositions, Texture, &textures.positions),
                (Slot::NeighbourVelocities, Texture, &textures.velocities),
                (Slot::NeighbourPressures, Texture, &textures.pressures),
            ],
            &[("EOS", spec.eos as f64)],
        );
        Some(Self {
            pass,
            wall_particles: boundary.sample_count,
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.pass.dispatch(encoder, self.wall_particles);
    }
}
