//! Density (W_poly6, plus the boundary's share: pseudo wall particle or boundary particles) and
//! pressure from the equation of state.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, shaders};
use crate::sim::NeighbourSearch;

pub struct Density {
    pass: BoundKernel,
    /// The workgroup width: `WORKGROUP_SIZE`, or the shared walk's lanes.
    group: u32,
}

impl Density {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        search: NeighbourSearch,
        shared_walk: Option<u32>,
    ) -> Result<Self> {
        let pass = passes::kernel(
            device,
            data,
            "density",
            &shaders::density(spec, shared_walk),
            &[
                ("EOS", spec.eos as f64),
                ("ALL_PAIRS", search.all_pairs_constant()),
                ("WALL_DENSITY", spec.wall_density as u32 as f64),
            ],
        )?;
        Ok(Self {
            pass,
            group: shared_walk.unwrap_or(crate::gpu::WORKGROUP_SIZE),
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        let Self { pass, group } = self;
        pass.kernel
            .dispatch(encoder, &pass.bind_group, particles, *group);
    }
}
