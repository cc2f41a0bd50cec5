//! Probes: one workgroup samples the scene's pressure, density and velocity points, height
//! gauges and obstacle forces from the sorted state when a sample is due (`[probes]`).

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, shaders};

pub struct Probes {
    pass: BoundKernel,
}

impl Probes {
    /// None unless the scene has probes.
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let pass = passes::kernel(
            device,
            data,
            "probes",
            &shaders::probes(spec),
            &[("PRESSURE_FORM", spec.pressure_form as f64)],
        )?;
        Ok(Self { pass })
    }

    /// One workgroup for all probes.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.pass
            .kernel
            .dispatch(encoder, &self.pass.bind_group, 1, 1);
    }
}
