//! DFSPH: the non-pressure forces, gravity and damping advance the velocity before the
//! constant-density solve.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, shaders};

pub struct DfsphPredict {
    pass: BoundKernel,
}

impl DfsphPredict {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let pass = passes::kernel(
            device,
            data,
            "dfsph_predict",
            &shaders::dfsph_predict(spec),
            &[
                ("GRAVITY", spec.gravity as u32 as f64),
                ("DAMPING", spec.damping as u32 as f64),
            ],
        )?;
        Ok(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
