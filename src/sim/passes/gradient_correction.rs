//! `[gradient_correction]`: each sorted particle's kernel gradient correction matrix, after
//! density (it weighs the neighbours by m / rho_j) and before the passes that apply pressure.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::neighbour_bindings;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

pub struct GradientCorrection {
    pass: BoundKernel,
}

impl GradientCorrection {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let correction = data.correction.as_ref()?;
        let mut entries = neighbour_bindings(data, StorageRead);
        entries.push((Slot::Correction, StorageReadWrite, correction));
        let mut views = crate::sim::passes::positions_and_boundary_views(data);
        views.push((
            Slot::NeighbourPressures,
            Texture,
            &data.neighbour_textures.pressures,
        ));
        let pass = BoundKernel::with_views(
            device,
            "gradient_correction",
            &shaders::gradient_correction(spec),
            &entries,
            &views,
            &[],
        );
        Some(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
