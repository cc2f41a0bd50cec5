//! DFSPH factor alpha_i of each sorted particle, from its fluid and static neighbours.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, dfsph_constants, shaders};

pub struct DfsphFactor {
    pass: BoundKernel,
    walls: Option<crate::sim::passes::dfsph_walls::DfsphWallFactor>,
}

impl DfsphFactor {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let pass = passes::kernel(
            device,
            data,
            "dfsph_factor",
            &shaders::dfsph_factor(spec),
            &dfsph_constants(spec, Solve::Density),
        )?;
        let walls = crate::sim::passes::dfsph_walls::DfsphWallFactor::new(device, data, spec)?;
        Ok(Self { pass, walls })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
        if let Some(walls) = &self.walls {
            walls.record(encoder);
        }
    }
}
