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
}

/// The width of the sort's grid cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CellSize {
    /// One kernel radius (the paper's, the default): 27 cells searched.
    #[default]
    KernelRadius,
    /// Half a kernel radius: 125 cells of an eighth the volume, ~42% less space searched for
    /// the same neighbours in more, shorter ranges; 7-18% faster steps on lavapipe
    /// (docs/benchmarks.md, which also says why it is not the default yet).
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
