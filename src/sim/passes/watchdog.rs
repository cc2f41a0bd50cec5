//! The per-frame health check: non-finite values, particles far outside the domain, the largest
//! speed and density, reduced into a 64-byte report.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;
use crate::sim::watchdog::WatchdogReport;

pub struct Watchdog {
    pass: BoundKernel,
}

impl Watchdog {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Self {
        use Binding::*;
        let pass = BoundKernel::new(
            device,
            "watchdog",
            &shaders::watchdog(),
            &[
                (Slot::Params, Uniform, &data.params),
                (Slot::Particles, StorageRead, &data.particles),
                (
                    Slot::WatchdogReport,
                    StorageReadWrite,
                    &data.watchdog_report,
                ),
                (Slot::GuardEvents, StorageRead, &data.guard_events),
            ],
            &[],
        );
        Self { pass }
    }

    pub fn record(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        data: &SimData,
        particles: u32,
    ) {
        queue.write_buffer(
            &data.watchdog_report,
            0,
            bytemuck::bytes_of(&WatchdogReport::EMPTY),
        );
        self.pass.dispatch(encoder, particles);
    }
}
