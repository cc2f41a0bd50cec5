//! One module per GPU pass, each beside `shaders/<name>.wgsl`. A pass holds its kernel and the
//! bind group that ties it to `SimData`; `record` appends its dispatch to an encoder.

pub mod density;
pub mod forces;
pub mod grid_count;
pub mod integrate;
pub mod reorder;
pub mod scan;
pub mod sort_cells;

use crate::gpu::COMMON_WGSL;

/// A pass's source with the shared SPH code in front.
pub(crate) fn sph_source(pass: &str) -> String {
    format!("{COMMON_WGSL}\n{pass}")
}

/// Grid neighbour lookup, for the passes that sum over neighbours.
const NEIGHBOURS_WGSL: &str = include_str!("../../../shaders/neighbours.wgsl");

/// A neighbour-summing pass's source: shared SPH code, grid lookup, then the pass.
pub(crate) fn neighbour_source(pass: &str) -> String {
    format!("{COMMON_WGSL}\n{NEIGHBOURS_WGSL}\n{pass}")
}
