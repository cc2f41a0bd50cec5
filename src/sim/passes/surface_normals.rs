//! Surface tension step 1 (Akinci 2013): surface normals from the colour-field gradient.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, shaders};

pub struct SurfaceNormals {
    pass: BoundKernel,
}

impl SurfaceNormals {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let source = shaders::surface_normals(spec);
        let pass = passes::kernel(device, data, "surface_normals", &source, &[])?;
        Ok(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
