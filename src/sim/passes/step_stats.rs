//! Adaptive time step, step 1: the largest speed and acceleration over all particles.

use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;

pub struct StepStats {
    pass: BoundKernel,
}

impl StepStats {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Option<Self> {
        use Binding::*;
        let adaptive = data.adaptive.as_ref()?;
        let kernel = Kernel::new(
            device,
            "step_stats",
            &shaders::step_stats(),
            &[Uniform, StorageRead, StorageRead, StorageReadWrite],
            &[],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &data.params,
                &data.sorted,
                &data.acceleration,
                &adaptive.stats,
            ],
        );
        Some(Self {
            pass: BoundKernel { kernel, bind_group },
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, data: &SimData, particles: u32) {
        if let Some(adaptive) = &data.adaptive {
            encoder.clear_buffer(&adaptive.stats, 0, None);
        }
        self.pass.dispatch(encoder, particles);
    }
}
