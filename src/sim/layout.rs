//! The buffer layout a plan makes: every buffer's label and size as a typed field, optional
//! groups for the effects that need them, and the scan's levels. `SimData` allocates exactly
//! this, so what `wgsph run --plan` lists is what the GPU holds.

use crate::scene::{BoundaryMethod, Scene};
use crate::sim::params::{Clock, Grid, Particle, SimParams, WallState};
use crate::sim::probes::{ProbeState, ProbeTable};

/// Scan blocks hold this many values; must match `BLOCK` in the scan shaders.
pub const SCAN_BLOCK: u32 = 1024;

/// One buffer: its label and size in bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferSize {
    pub name: &'static str,
    pub bytes: u64,
}

const fn buffer(name: &'static str, bytes: u64) -> BufferSize {
    BufferSize { name, bytes }
}

/// One level of the multi-level scan: `len` values in `blocks` blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanLevelSize {
    pub len: u32,
    pub blocks: u32,
}

impl ScanLevelSize {
    /// Its uniform (16 bytes) and its block sums and their prefix (each at least 16 bytes).
    pub fn bytes(&self) -> u64 {
        16 + 2 * (self.blocks as u64 * 4).max(16)
    }
}

/// The most values one workgroup scans alone (each of its 256 lanes a run of up to 32,
/// scan_single.wgsl): a grid this small is scanned in one dispatch.
pub const SINGLE_SCAN_MAX: u32 = 256 * 32;

/// Whether a grid of `len` cells is scanned by one workgroup (scan_single.wgsl): more than one
/// block, at most `SINGLE_SCAN_MAX`.
pub fn single_workgroup_scan(len: u32) -> bool {
    len > SCAN_BLOCK && len <= SINGLE_SCAN_MAX
}

/// Block counts of each scan level for `len` values, bottom up, until one block remains; one
/// level up to `SINGLE_SCAN_MAX` values.
pub fn scan_level_lengths(len: u32) -> Vec<u32> {
    let mut lengths = vec![len];
    if len <= SINGLE_SCAN_MAX {
        return lengths;
    }
    while *lengths.last().unwrap() > SCAN_BLOCK {
        let next = lengths.last().unwrap().div_ceil(SCAN_BLOCK);
        lengths.push(next);
    }
    lengths
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdaptiveLayout {
    pub step_stats: BufferSize,
    pub clock: BufferSize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DfsphLayout {
    pub settings: BufferSize,
    pub log: BufferSize,
    pub factor: BufferSize,
    pub kappa: BufferSize,
    pub dispatch: BufferSize,
    pub static_gradients: BufferSize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BoundaryLayout {
    pub samples: BufferSize,
    pub cell_start: BufferSize,
    pub cell_count: BufferSize,
    /// Dummy-particle walls only.
    pub wall_state: Option<BufferSize>,
    /// DFSPH walls with their own pressure only: two vec4s a sample.
    pub dfsph_walls: Option<BufferSize>,
    /// DFSPH walls with their own pressure only: each sample's fluid neighbours, and each
    /// fluid particle's wall neighbours (a count, then the indices), listed once a step.
    pub dfsph_wall_lists: Option<[BufferSize; 2]>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ProbeLayout {
    pub table: BufferSize,
    pub state: BufferSize,
    pub saved_state: BufferSize,
    pub rows: BufferSize,
    /// Rows the buffer holds between two read-backs.
    pub capacity: u32,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BufferLayout {
    pub params: BufferSize,
    pub particles: BufferSize,
    pub sorted: BufferSize,
    pub acceleration: BufferSize,
    pub particle_cell: BufferSize,
    pub particle_rank: BufferSize,
    pub cell_count: BufferSize,
    pub cell_start: BufferSize,
    pub watchdog_report: BufferSize,
    pub checkpoint: BufferSize,
    pub guard_events: BufferSize,
    pub step_neighbour_count: BufferSize,
    pub step_neighbours: BufferSize,
    /// The neighbour textures' shape (`NeighbourTextureSize`) and each one's bytes.
    pub neighbour_textures: NeighbourTextureSize,
    pub scan_levels: Vec<ScanLevelSize>,
    pub obstacles: Option<BufferSize>,
    pub gradient_correction: Option<BufferSize>,
    pub surface_normals: Option<BufferSize>,
    pub dfsph: Option<DfsphLayout>,
    pub adaptive: Option<AdaptiveLayout>,
    pub boundary: Option<BoundaryLayout>,
    pub probes: Option<ProbeLayout>,
}

/// Texels per row of the neighbour textures: a power of two, so a particle's texel is its
/// index's low bits and high bits.
pub const NEIGHBOUR_TEXTURE_WIDTH: u32 = 4096;

/// The neighbour textures (positions, velocities, density and pressure of the sorted particles,
/// one rgba32float texel each): `NEIGHBOUR_TEXTURE_WIDTH` texels a row, `rows` rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NeighbourTextureSize {
    pub rows: u32,
}

impl NeighbourTextureSize {
    pub fn for_particles(particles: u64) -> Self {
        Self {
            rows: particles.div_ceil(NEIGHBOUR_TEXTURE_WIDTH as u64).max(1) as u32,
        }
    }

    pub fn extent(self) -> wgpu::Extent3d {
        wgpu::Extent3d {
            width: NEIGHBOUR_TEXTURE_WIDTH,
            height: self.rows,
            depth_or_array_layers: 1,
        }
    }

    /// One texture's bytes.
    pub fn bytes(self) -> u64 {
        NEIGHBOUR_TEXTURE_WIDTH as u64 * self.rows as u64 * 16
    }

    /// The three textures as entries of the buffer list.
    pub fn as_buffers(self) -> [BufferSize; 3] {
        [
            buffer("neighbour positions (texture)", self.bytes()),
            buffer("neighbour velocities (texture)", self.bytes()),
            buffer("neighbour pressures (texture)", self.bytes()),
        ]
    }
}

/// Fluid neighbours the density pass lists per particle for the passes after it in the step
/// (forces, DFSPH's factor and solves); a particle with more is walked through the grid by
/// them instead (the same neighbours in the same order).
pub const STEP_NEIGHBOUR_CAPACITY: u32 = 48;

impl BufferLayout {
    /// The buffers a scene's step needs for `particles` particles in `grid`, with
    /// `boundary_samples` static wall samples (zero without).
    pub fn new(scene: &Scene, particles: u64, grid: Grid, boundary_samples: usize) -> Self {
        let n = particles;
        let cells = grid.cell_count();
        let particle_bytes = n * std::mem::size_of::<Particle>() as u64;
        let effects = &scene.effects;
        let size_of = |bytes: usize| bytes as u64;
        Self {
            params: buffer("sim params", size_of(std::mem::size_of::<SimParams>())),
            particles: buffer("particles", particle_bytes),
            sorted: buffer("sorted particles", particle_bytes),
            acceleration: buffer("acceleration", n * 16),
            particle_cell: buffer("particle cell", n * 4),
            particle_rank: buffer("particle rank", n * 4),
            cell_count: buffer("cell count", cells * 4),
            cell_start: buffer("cell start", cells * 4),
            watchdog_report: buffer(
                "watchdog report",
                size_of(std::mem::size_of::<crate::sim::watchdog::WatchdogReport>()),
            ),
            checkpoint: buffer("checkpoint", particle_bytes),
            guard_events: buffer("guard events", 8),
            step_neighbour_count: buffer("step neighbour count", n * 4),
            step_neighbours: buffer("step neighbours", n * STEP_NEIGHBOUR_CAPACITY as u64 * 4),
            neighbour_textures: NeighbourTextureSize::for_particles(n),
            scan_levels: scan_level_lengths(cells as u32)
                .into_iter()
                .map(|len| ScanLevelSize {
                    len,
                    blocks: len.div_ceil(SCAN_BLOCK),
                })
                .collect(),
            obstacles: (!scene.obstacles.is_empty())
                .then(|| buffer("obstacles", scene.obstacles.len() as u64 * 32)),
            gradient_correction: effects
                .gradient_correction
                .is_some()
                .then(|| buffer("gradient correction", n * 48)),
            surface_normals: effects
                .surface_tension
                .is_some()
                .then(|| buffer("surface normals", n * 16)),
            dfsph: effects.pressure.dfsph().map(|_| DfsphLayout {
                settings: buffer(
                    "dfsph settings",
                    size_of(std::mem::size_of::<crate::sim::dfsph::DfsphSettings>()),
                ),
                log: buffer("dfsph log", crate::sim::dfsph::LOG_BYTES),
                factor: buffer("dfsph factor", n * 4),
                kappa: buffer("dfsph kappa", n * 8),
                // The fluid passes' indirect arguments, then the walls' own pass's at 16 bytes.
                dispatch: buffer("dfsph dispatch", 32),
                static_gradients: buffer("dfsph static grads", n * 32),
            }),
            adaptive: scene.adaptive.is_some().then(|| AdaptiveLayout {
                step_stats: buffer("step stats", 8),
                clock: buffer("clock", size_of(std::mem::size_of::<Clock>())),
            }),
            boundary: (boundary_samples > 0).then(|| BoundaryLayout {
                samples: buffer("boundary samples", boundary_samples as u64 * 16),
                cell_start: buffer("boundary cell start", cells * 4),
                cell_count: buffer("boundary cell count", cells * 4),
                wall_state: matches!(effects.boundary, BoundaryMethod::DummyParticles(_)).then(
                    || {
                        buffer(
                            "wall state",
                            boundary_samples as u64 * size_of(std::mem::size_of::<WallState>()),
                        )
                    },
                ),
                dfsph_walls: effects
                    .dfsph_solved_walls()
                    .then(|| buffer("dfsph walls", boundary_samples as u64 * 32)),
                dfsph_wall_lists: effects.dfsph_solved_walls().then(|| {
                    let capacity = STEP_NEIGHBOUR_CAPACITY as u64;
                    [
                        buffer("dfsph wall fluid", boundary_samples as u64 * capacity * 4),
                        buffer("dfsph fluid walls", n * (capacity + 1) * 4),
                    ]
                }),
            }),
            probes: scene.probes.as_ref().map(|probes| {
                let capacity = crate::sim::probes::row_capacity(
                    scene,
                    crate::sim::stepping::MAX_ADAPTIVE_BATCH,
                );
                let state_bytes = size_of(std::mem::size_of::<ProbeState>());
                ProbeLayout {
                    table: buffer("probe table", size_of(std::mem::size_of::<ProbeTable>())),
                    state: buffer("probe state", state_bytes),
                    saved_state: buffer("probe state checkpoint", state_bytes),
                    rows: buffer(
                        "probe rows",
                        capacity as u64 * (probes.row_width() as u64 + 1) * 4,
                    ),
                    capacity,
                }
            }),
        }
    }

    /// Every buffer and texture in the order the plan lists them, the scan's levels as one
    /// entry.
    pub fn buffers(&self) -> Vec<BufferSize> {
        let mut out = self.storage_buffers();
        out.extend(self.neighbour_textures.as_buffers());
        out
    }

    /// The storage and uniform buffers alone (the textures have their own limit:
    /// `data::check_limits`).
    pub fn storage_buffers(&self) -> Vec<BufferSize> {
        let mut out = vec![
            self.params,
            self.particles,
            self.sorted,
            self.acceleration,
            self.particle_cell,
            self.particle_rank,
            self.cell_count,
            self.cell_start,
            self.watchdog_report,
            self.checkpoint,
            self.guard_events,
            self.step_neighbour_count,
            self.step_neighbours,
            buffer(
                "scan levels",
                self.scan_levels.iter().map(ScanLevelSize::bytes).sum(),
            ),
        ];
        out.extend(self.obstacles);
        out.extend(self.gradient_correction);
        out.extend(self.surface_normals);
        if let Some(d) = &self.dfsph {
            out.extend([
                d.settings,
                d.log,
                d.factor,
                d.kappa,
                d.dispatch,
                d.static_gradients,
            ]);
        }
        if let Some(a) = &self.adaptive {
            out.extend([a.step_stats, a.clock]);
        }
        if let Some(b) = &self.boundary {
            out.extend([b.samples, b.cell_start, b.cell_count]);
            out.extend(b.wall_state);
            out.extend(b.dfsph_walls);
            out.extend(b.dfsph_wall_lists.into_iter().flatten());
        }
        if let Some(p) = &self.probes {
            out.extend([p.table, p.state, p.saved_state, p.rows]);
        }
        out
    }

    pub fn total_bytes(&self) -> u64 {
        self.buffers().iter().map(|b| b.bytes).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::scan_level_lengths;

    #[test]
    fn scan_levels_shrink_to_one_block_or_one_workgroup() {
        assert_eq!(scan_level_lengths(100), vec![100]);
        assert_eq!(scan_level_lengths(1024), vec![1024]);
        assert_eq!(scan_level_lengths(1025), vec![1025]);
        assert_eq!(scan_level_lengths(8192), vec![8192]);
        assert_eq!(scan_level_lengths(8193), vec![8193, 9]);
        assert_eq!(scan_level_lengths(2_000_000), vec![2_000_000, 1954, 2]);
    }
}
