//! Adaptive time step, step 2: the CFL step, clipped to the next output frame, on the GPU clock.

use crate::gpu::{Binding, Kernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;

pub struct TimeStep {
    kernel: Kernel,
    bind_group: wgpu::BindGroup,
}

impl TimeStep {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Option<Self> {
        use Binding::*;
        let adaptive = data.adaptive.as_ref()?;
        let kernel = Kernel::new(
            device,
            "time_step",
            &shaders::time_step(),
            &[Uniform, StorageRead, StorageReadWrite],
            &[],
        );
        let bind_group = kernel.bind(device, &[&data.params, &adaptive.stats, &adaptive.clock]);
        Some(Self { kernel, bind_group })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.kernel.dispatch(encoder, &self.bind_group, 1, 1);
    }
}
