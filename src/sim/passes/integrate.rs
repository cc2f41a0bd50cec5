//! Gravity, symplectic Euler and the impulse box boundary; writes the next state.

use crate::gpu::COMMON_WGSL;
use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;

pub struct Integrate {
    pass: BoundKernel,
}

impl Integrate {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Self {
        use Binding::*;
        // Adaptive runs read their step from the clock; fixed ones never bind it.
        let clock = data.adaptive.as_ref().map(|a| &a.clock);
        let clock_source = match clock {
            Some(_) => include_str!("../../../shaders/clock_binding.wgsl"),
            None => include_str!("../../../shaders/clock_none.wgsl"),
        };
        let source = format!(
            "{COMMON_WGSL}\n{clock_source}\n{}",
            include_str!("../../../shaders/integrate.wgsl")
        );
        let mut bindings = vec![
            (0, Uniform),
            (1, StorageRead),
            (2, StorageRead),
            (3, StorageReadWrite),
        ];
        let mut buffers = vec![
            (0, &data.params),
            (1, &data.sorted),
            (2, &data.acceleration),
            (3, &data.particles),
        ];
        if let Some(clock) = clock {
            bindings.push((4, StorageRead));
            buffers.push((4, clock));
        }
        let kernel = Kernel::with_bindings(
            device,
            "integrate",
            &source,
            &bindings,
            &[
                ("GRAVITY", spec.gravity as u32 as f64),
                ("ADAPTIVE", clock.is_some() as u32 as f64),
            ],
        );
        let bind_group = kernel.bind_numbered(device, &buffers);
        Self {
            pass: BoundKernel { kernel, bind_group },
        }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
