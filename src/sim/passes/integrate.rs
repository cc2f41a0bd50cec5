//! Gravity, symplectic Euler and the impulse box boundary; writes the next state.

use crate::gpu::{Binding, Kernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::sph_source;

pub struct Integrate {
    kernel: Kernel,
    bind_group: wgpu::BindGroup,
}

impl Integrate {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Self {
        use Binding::*;
        let kernel = Kernel::new(
            device,
            "integrate",
            &sph_source(include_str!("../../../shaders/integrate.wgsl")),
            &[Uniform, StorageRead, StorageRead, StorageReadWrite],
            &[("GRAVITY", spec.gravity as u32 as f64)],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &data.params,
                &data.sorted,
                &data.acceleration,
                &data.particles,
            ],
        );
        Self { kernel, bind_group }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.kernel.dispatch(
            encoder,
            &self.bind_group,
            particles,
            crate::gpu::WORKGROUP_SIZE,
        );
    }
}
