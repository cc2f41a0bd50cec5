//! The per-frame health check: non-finite values, particles far outside the domain, the largest
//! speed and density, reduced into a 64-byte report.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::passes::{self, shaders};
use crate::sim::watchdog::WatchdogReport;

pub struct Watchdog {
    pass: BoundKernel,
}

impl Watchdog {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Result<Self> {
        let pass = passes::kernel(device, data, "watchdog", &shaders::watchdog(), &[])?;
        Ok(Self { pass })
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
