//! How a simulation is built beyond what its scene says: the neighbour search, the order within
//! grid cells, the DFSPH convergence check and the cell width.

use crate::scene::Scene;
use crate::sim::dfsph::DfsphCheck;
use crate::sim::params::Grid;

/// How density and forces find neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NeighbourSearch {
    /// Counting sort into a uniform grid, then the 27 surrounding cells (the paper's method).
    #[default]
    Grid,
    /// Every particle against every other, without sorting: the paper's ablation baseline.
    AllPairs,
}

impl NeighbourSearch {
    pub(crate) fn all_pairs_constant(self) -> f64 {
        match self {
            NeighbourSearch::Grid => 0.0,
            NeighbourSearch::AllPairs => 1.0,
        }
    }
}

/// The order of particles inside a grid cell after the sort.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CellOrder {
    /// By particle id: float sums, hence whole runs, are bit-reproducible on one adapter.
    #[default]
    ById,
    /// Whatever order the atomic count produced (the paper's sort): a little cheaper, but runs
    /// of one scene may differ in the last bits and then diverge.
    Arbitrary,
}

/// How a simulation is built beyond what its scene says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SimOptions {
    pub search: NeighbourSearch,
    pub cell_order: CellOrder,
    /// DFSPH scenes: how the host learns that a solve has converged.
    pub dfsph_check: DfsphCheck,
    /// The grid's cell width.
    pub cell_size: CellSize,
    /// How density's lanes walk the cells around their particles.
    pub density_walk: DensityWalk,
}

/// How density's lanes walk the grid cells around their particles. Either walk visits every
/// neighbour in the same order, so the results are bit for bit the same; only the time differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DensityWalk {
    /// `Shared` on a CPU adapter, `PerParticle` on any other.
    #[default]
    ForAdapter,
    /// Each invocation walks its own particle's cells (workgroups of `WORKGROUP_SIZE`).
    PerParticle,
    /// Workgroups as wide as the adapter's subgroups (its SIMD lanes on a CPU): a group of
    /// consecutive sorted particles in one row of cells walks the cells around all of them
    /// together, every lane taking the same candidate at once. A CPU driver then runs one loop
    /// without diverging lanes, for a few more candidates per particle; a GPU would lose more
    /// to the small workgroups than it gains.
    Shared,
}

impl DensityWalk {
    /// The workgroup width of the shared walk on this adapter, or None for the per-particle walk.
    pub fn shared_lanes(self, adapter: &wgpu::AdapterInfo) -> Option<u32> {
        let shared = match self {
            DensityWalk::ForAdapter => adapter.device_type == wgpu::DeviceType::Cpu,
            DensityWalk::PerParticle => false,
            DensityWalk::Shared => true,
        };
        // llvmpipe's subgroups are its SIMD width in 32-bit lanes (8 at 256 bits).
        let lanes = match adapter.subgroup_max_size {
            lanes @ 4..=64 => lanes,
            _ => 8,
        };
        shared.then_some(lanes)
    }
}

/// The width of the sort's grid cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CellSize {
    /// One kernel radius (the paper's, the default): 27 cells searched.
    #[default]
    KernelRadius,
    /// Half a kernel radius: 125 cells of an eighth the volume, less space searched for the
    /// same neighbours in more, shorter ranges; not the default (docs/benchmarks.md measures
    /// both).
    HalfKernelRadius,
}

impl CellSize {
    pub fn cells_per_kernel_radius(self) -> u32 {
        match self {
            CellSize::KernelRadius => 1,
            CellSize::HalfKernelRadius => 2,
        }
    }
}

impl SimOptions {
    /// The grid these options sort a scene into.
    pub fn grid(&self, scene: &Scene) -> Grid {
        Grid::with_cells(scene, self.cell_size.cells_per_kernel_radius())
    }
}

impl From<NeighbourSearch> for SimOptions {
    fn from(search: NeighbourSearch) -> Self {
        Self {
            search,
            ..Default::default()
        }
    }
}
