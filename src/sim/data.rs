//! Particle and grid buffers only; the passes that read and write them live in `passes/`.

use wgpu::util::DeviceExt;
use wgpu::BufferUsages as U;

use crate::error::{Error, Result};
use crate::gpu::GpuContext;
use crate::sim::params::{Grid, Particle, SimParams};
use crate::sim::plan::Plan;

/// Scan blocks hold this many values; must match `BLOCK` in the scan shaders.
pub const SCAN_BLOCK: u32 = 256;

pub struct SimData {
    pub params: wgpu::Buffer,
    /// The state between steps (the paper's "particles (1)"); also the renderer's vertex buffer.
    pub particles: wgpu::Buffer,
    /// The state sorted by cell (the paper's "particles (2)"); density and forces work on it.
    pub sorted: wgpu::Buffer,
    pub acceleration: wgpu::Buffer,
    pub particle_cell: wgpu::Buffer,
    pub particle_rank: wgpu::Buffer,
    pub cell_count: wgpu::Buffer,
    /// Exclusive prefix sum of `cell_count`: index of each cell's first particle in `sorted`.
    pub cell_start: wgpu::Buffer,
    /// The scan's upper levels: block sums and their scans.
    pub scan_levels: Vec<ScanLevel>,
    /// Boundary particles, when the scene's boundary is made of them.
    pub boundary: Option<BoundaryBuffers>,
    /// The adaptive time step's reduction target and clock, when the scene's step adapts.
    pub adaptive: Option<AdaptiveBuffers>,
    /// Surface normals, when the scene has surface tension.
    pub normals: Option<wgpu::Buffer>,
    /// `[gradient_correction]`: each sorted particle's correction matrix L_i (a WGSL
    /// mat3x3<f32>: three columns of 16 bytes).
    pub correction: Option<wgpu::Buffer>,
    /// Obstacle boxes (min, max as vec4 pairs) for the integrate guard, when the scene has any.
    pub obstacles: Option<wgpu::Buffer>,
    /// The DFSPH solver's buffers, when the scene's pressure model is DFSPH.
    pub dfsph: Option<DfsphBuffers>,
    /// The per-frame watchdog's reduced report.
    pub watchdog_report: wgpu::Buffer,
    /// How many times integrate's guard moved a particle since the last watchdog report.
    pub guard_events: wgpu::Buffer,
    /// The state at the start of the current frame: the last good state if the frame fails.
    pub checkpoint: wgpu::Buffer,
}

pub struct AdaptiveBuffers {
    /// Bit patterns of the largest speed and acceleration of the current step.
    pub stats: wgpu::Buffer,
    /// `Clock`: simulated time, current dt, the frame being stepped to, step count, dt range.
    pub clock: wgpu::Buffer,
}

pub struct DfsphBuffers {
    /// `DfsphSettings` (uniform).
    pub settings: wgpu::Buffer,
    /// `DfsphLog`: the running solve's state and one record per step.
    pub log: wgpu::Buffer,
    /// alpha_i of each sorted particle.
    pub factor: wgpu::Buffer,
    /// kappa_i of the current iteration.
    pub kappa: wgpu::Buffer,
    /// Workgroup counts of the solve's indirect dispatches (zero once converged).
    pub dispatch: wgpu::Buffer,
}

/// Static boundary samples (xyz, psi) sorted by cell, with their own cell starts and counts.
pub struct BoundaryBuffers {
    pub samples: wgpu::Buffer,
    pub sample_count: u32,
    pub cell_start: wgpu::Buffer,
    pub cell_count: wgpu::Buffer,
    /// Dummy-particle walls: each sample's extrapolated `WallState`.
    pub wall_state: Option<wgpu::Buffer>,
}

/// One level of the multi-level scan: `values` scanned into `prefix`, block totals to `sums`.
pub struct ScanLevel {
    pub len: u32,
    pub uniform: wgpu::Buffer,
    pub sums: wgpu::Buffer,
    /// The scanned `sums`, i.e. the next level's `prefix` (for the top level: unused, len 1).
    pub sums_prefix: wgpu::Buffer,
}

fn storage(device: &wgpu::Device, label: &str, size: u64, extra: U) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16),
        usage: U::STORAGE | U::COPY_SRC | U::COPY_DST | extra,
        mapped_at_creation: false,
    })
}

/// Block counts of each scan level for `len` values, bottom up, until one block remains.
pub fn scan_level_lengths(len: u32) -> Vec<u32> {
    let mut lengths = vec![len];
    while *lengths.last().unwrap() > SCAN_BLOCK {
        let next = lengths.last().unwrap().div_ceil(SCAN_BLOCK);
        lengths.push(next);
    }
    lengths
}

/// Checks that every buffer fits the adapter before anything is allocated.
pub fn check_limits(ctx: &GpuContext, particle_count: u64, grid: Grid) -> Result<()> {
    let max = ctx
        .limits
        .max_storage_buffer_binding_size
        .min(ctx.limits.max_buffer_size);
    let particle_bytes = particle_count * std::mem::size_of::<Particle>() as u64;
    if particle_bytes > max {
        return Err(Error::TooLarge {
            what: format!("{particle_count} particles"),
            needed: format!(
                "{particle_bytes} bytes (at most {} particles fit)",
                max / std::mem::size_of::<Particle>() as u64
            ),
            allowed: max,
        });
    }
    let cell_bytes = grid.cell_count() * 4;
    if cell_bytes > max || grid.cell_count() > u32::MAX as u64 {
        return Err(Error::TooLarge {
            what: format!("a grid of {:?} cells", grid.dims),
            needed: format!("{cell_bytes} bytes (use a larger kernel radius or a smaller domain)"),
            allowed: max,
        });
    }
    Ok(())
}

impl SimData {
    /// Allocates exactly the buffers `plan` lists, at the sizes it gives.
    pub fn new(
        ctx: &GpuContext,
        plan: &Plan,
        params: &SimParams,
        particles: &[Particle],
        boundary: Option<&crate::sim::boundary::BoundarySamples>,
        obstacles: &[crate::scene::Aabb],
        dfsph: Option<&crate::sim::dfsph::DfsphSettings>,
    ) -> Self {
        let device = &ctx.device;
        let size = |name| plan.buffer_bytes(name);
        let params_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("sim params"),
            contents: bytemuck::bytes_of(params),
            usage: U::UNIFORM | U::COPY_DST,
        });
        let particle_buffer = storage(device, "particles", size("particles"), U::VERTEX);
        ctx.queue
            .write_buffer(&particle_buffer, 0, bytemuck::cast_slice(particles));

        debug_assert!(size("scan levels") > 0);
        let scan_levels = scan_level_lengths(params.cell_count)
            .into_iter()
            .map(|len| {
                let blocks = len.div_ceil(SCAN_BLOCK) as u64;
                ScanLevel {
                    len,
                    uniform: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("scan params"),
                        contents: bytemuck::cast_slice(&[len, 0, 0, 0]),
                        usage: U::UNIFORM,
                    }),
                    sums: storage(device, "scan block sums", blocks * 4, U::empty()),
                    sums_prefix: storage(device, "scan block prefix", blocks * 4, U::empty()),
                }
            })
            .collect();

        Self {
            params: params_buffer,
            particles: particle_buffer,
            sorted: storage(
                device,
                "sorted particles",
                size("sorted particles"),
                U::VERTEX,
            ),
            acceleration: storage(device, "acceleration", size("acceleration"), U::empty()),
            particle_cell: storage(device, "particle cell", size("particle cell"), U::empty()),
            particle_rank: storage(device, "particle rank", size("particle rank"), U::empty()),
            cell_count: storage(device, "cell count", size("cell count"), U::empty()),
            cell_start: storage(device, "cell start", size("cell start"), U::empty()),
            scan_levels,
            watchdog_report: storage(
                device,
                "watchdog report",
                size("watchdog report"),
                U::empty(),
            ),
            checkpoint: storage(device, "checkpoint", size("checkpoint"), U::empty()),
            guard_events: storage(device, "guard events", size("guard events"), U::empty()),
            obstacles: (!obstacles.is_empty()).then(|| {
                let boxes: Vec<[f32; 4]> = obstacles
                    .iter()
                    .flat_map(|b| [b.min.extend(0.0).to_array(), b.max.extend(0.0).to_array()])
                    .collect();
                let buffer = storage(device, "obstacles", size("obstacles"), U::empty());
                ctx.queue
                    .write_buffer(&buffer, 0, bytemuck::cast_slice(&boxes));
                buffer
            }),
            normals: plan.specialisation.surface_tension.then(|| {
                storage(
                    device,
                    "surface normals",
                    size("surface normals"),
                    U::empty(),
                )
            }),
            correction: (plan.specialisation.gradient_correction != 0).then(|| {
                storage(
                    device,
                    "gradient correction",
                    size("gradient correction"),
                    U::empty(),
                )
            }),
            adaptive: plan.specialisation.adaptive.then(|| AdaptiveBuffers {
                stats: storage(device, "step stats", size("step stats"), U::empty()),
                clock: storage(device, "clock", size("clock"), U::empty()),
            }),
            dfsph: dfsph.map(|settings| {
                let settings_buffer =
                    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("dfsph settings"),
                        contents: bytemuck::bytes_of(settings),
                        usage: U::UNIFORM,
                    });
                debug_assert_eq!(
                    size("dfsph settings"),
                    std::mem::size_of_val(settings) as u64
                );
                DfsphBuffers {
                    settings: settings_buffer,
                    log: storage(device, "dfsph log", size("dfsph log"), U::empty()),
                    factor: storage(device, "dfsph factor", size("dfsph factor"), U::empty()),
                    kappa: storage(device, "dfsph kappa", size("dfsph kappa"), U::empty()),
                    dispatch: storage(
                        device,
                        "dfsph dispatch",
                        size("dfsph dispatch"),
                        U::INDIRECT,
                    ),
                }
            }),
            boundary: boundary.map(|b| {
                let upload = |name: &'static str, bytes: &[u8]| {
                    debug_assert_eq!(bytes.len() as u64, size(name));
                    let buffer = storage(device, name, size(name), U::empty());
                    ctx.queue.write_buffer(&buffer, 0, bytes);
                    buffer
                };
                BoundaryBuffers {
                    samples: upload("boundary samples", bytemuck::cast_slice(&b.samples)),
                    sample_count: b.samples.len() as u32,
                    cell_start: upload("boundary cell start", bytemuck::cast_slice(&b.cell_start)),
                    cell_count: upload("boundary cell count", bytemuck::cast_slice(&b.cell_count)),
                    wall_state: plan.specialisation.wall_pressure.then(|| {
                        let rest: Vec<crate::sim::params::WallState> = b
                            .rest_fluid_density
                            .iter()
                            .map(|&rest_fluid_density| crate::sim::params::WallState {
                                velocity: [0.0; 3],
                                pressure: 0.0,
                                density: params.rest_density,
                                rest_fluid_density,
                                _pad: [0.0; 2],
                            })
                            .collect();
                        upload("wall state", bytemuck::cast_slice(&rest))
                    }),
                }
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::scan_level_lengths;

    #[test]
    fn scan_levels_shrink_to_one_block() {
        assert_eq!(scan_level_lengths(100), vec![100]);
        assert_eq!(scan_level_lengths(256), vec![256]);
        assert_eq!(scan_level_lengths(257), vec![257, 2]);
        assert_eq!(scan_level_lengths(70_000), vec![70_000, 274, 2]);
    }
}
