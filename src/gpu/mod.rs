//! GPU plumbing shared by the simulation and the renderer: the device, typed pipeline helpers and
//! the one padded read-back helper.

mod context;
mod kernel;
pub mod profile;
mod readback;

pub use context::GpuContext;
pub use kernel::{dispatch_size, reflect, Binding, BoundKernel, Kernel, Resource, WORKGROUP_SIZE};
pub use readback::{read_buffer, read_buffer_as, read_texture_rgba8, PendingRead};

/// Shared WGSL: SPH kernels, the parameter block and grid helpers. Every pass is compiled with it.
pub const COMMON_WGSL: &str = include_str!("../../shaders/lib/common.wgsl");
