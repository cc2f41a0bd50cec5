//! `[gradient_correction]`: each sorted particle's kernel gradient correction matrix, after
//! density (it weighs the neighbours by m / rho_j) and before the passes that apply pressure.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, shaders};

pub struct GradientCorrection {
    pass: BoundKernel,
}

impl GradientCorrection {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let source = shaders::gradient_correction(spec);
        let pass = passes::kernel(device, data, "gradient_correction", &source, &[])?;
        Ok(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
