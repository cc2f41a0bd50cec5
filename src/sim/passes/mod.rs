//! One module per GPU pass, each beside `shaders/passes/<name>.wgsl` (composed by `shaders.rs`). A pass holds its kernel and the
//! bind group that ties it to `SimData`; `record` appends its dispatch to an encoder.

pub mod density;
pub mod dfsph_check;
pub mod dfsph_correct;
pub mod dfsph_factor;
pub mod dfsph_predict;
pub mod dfsph_source;
pub mod dfsph_walls;
pub mod dfsph_warm_start;
pub mod forces;
pub mod gradient_correction;
pub mod grid_count;
pub mod integrate;
pub mod neighbour_textures;
pub mod probes;
pub mod reorder;
pub mod scan;
pub mod shaders;
pub mod slots;
pub mod sort_cells;
pub mod surface_normals;
pub mod time_step;
pub mod wall_pressure;
pub mod watchdog;

use slots::Slot;

/// The gradient correction matrices, when the scene corrects.
pub(crate) fn correction_binding(
    data: &crate::sim::data::SimData,
) -> Option<(Slot, crate::gpu::Binding, &wgpu::Buffer)> {
    data.correction
        .as_ref()
        .map(|c| (Slot::Correction, crate::gpu::Binding::StorageRead, c))
}

/// The boundary particles' bindings (their grid and samples), when present; with a lifted
/// obstacle, the obstacles and the clock their lift follows (boundary_lift.wgsl).
pub(crate) fn boundary_bindings(
    data: &crate::sim::data::SimData,
) -> Vec<(Slot, crate::gpu::Binding, &wgpu::Buffer)> {
    use crate::gpu::Binding::StorageRead;
    let Some(b) = &data.boundary else {
        return vec![];
    };
    let mut entries = vec![
        (Slot::BoundaryCellStart, StorageRead, &b.cell_start),
        (Slot::BoundaryCellCount, StorageRead, &b.cell_count),
        (Slot::BoundarySamples, StorageRead, &b.samples),
    ];
    if data.lifted_obstacles {
        if let (Some(obstacles), Some(adaptive)) = (&data.obstacles, &data.adaptive) {
            entries.push((Slot::Obstacles, StorageRead, obstacles));
            entries.push((Slot::LiftClock, StorageRead, &adaptive.clock));
        }
    }
    entries
}

/// The boundary samples' texture, when the walls are made of samples: every pass composed with
/// the boundary's walks binds it (`BoundKernel::with_views`).
pub(crate) fn boundary_views(
    data: &crate::sim::data::SimData,
) -> Vec<(Slot, crate::gpu::Binding, &wgpu::TextureView)> {
    data.boundary
        .iter()
        .map(|b| {
            (
                Slot::BoundarySampleTexels,
                crate::gpu::Binding::Texture,
                &b.sample_texels,
            )
        })
        .collect()
}

/// The sorted positions' and velocities' textures as the pass that fills them after the sort
/// binds them (`sort_cells`, or `neighbour_textures` where the cells are not ordered).
pub(crate) fn neighbour_texture_writes(
    data: &crate::sim::data::SimData,
) -> [(Slot, crate::gpu::Binding, &wgpu::TextureView); 2] {
    use crate::gpu::Binding::StorageTextureWrite;
    let textures = &data.neighbour_textures;
    [
        (
            Slot::NeighbourPositions,
            StorageTextureWrite,
            &textures.positions,
        ),
        (
            Slot::NeighbourVelocities,
            StorageTextureWrite,
            &textures.velocities,
        ),
    ]
}

/// The sorted positions' texture and the boundary samples' one: what the passes composed with
/// `lib/neighbour_positions.wgsl` and the boundary bind (DFSPH's factor, solves and walls, the
/// gradient correction).
pub(crate) fn positions_and_boundary_views(
    data: &crate::sim::data::SimData,
) -> Vec<(Slot, crate::gpu::Binding, &wgpu::TextureView)> {
    let mut views = vec![(
        Slot::NeighbourPositions,
        crate::gpu::Binding::Texture,
        &data.neighbour_textures.positions,
    )];
    views.extend(boundary_views(data));
    views
}

/// What every neighbour-loop pass binds: the parameters, the sorted particles (with
/// `particles` access), the grid's cell starts and counts and the boundary samples.
pub(crate) fn neighbour_bindings(
    data: &crate::sim::data::SimData,
    particles: crate::gpu::Binding,
) -> Vec<(Slot, crate::gpu::Binding, &wgpu::Buffer)> {
    use crate::gpu::Binding::{StorageRead, Uniform};
    let mut entries = vec![
        (Slot::Params, Uniform, &data.params),
        (Slot::Sorted, particles, &data.sorted),
        (Slot::CellStart, StorageRead, &data.cell_start),
        (Slot::CellCount, StorageRead, &data.cell_count),
    ];
    entries.extend(boundary_bindings(data));
    entries
}

/// The step's neighbour list: written by density, read by the passes after it.
pub(crate) fn step_neighbour_bindings(
    data: &crate::sim::data::SimData,
    access: crate::gpu::Binding,
) -> [(Slot, crate::gpu::Binding, &wgpu::Buffer); 2] {
    [
        (Slot::StepNeighbourCount, access, &data.step_neighbour_count),
        (Slot::StepNeighbours, access, &data.step_neighbours),
    ]
}

/// The overridable constants of a DFSPH pass for one solve.
pub(crate) fn dfsph_constants(
    spec: crate::sim::params::Specialisation,
    solve: crate::sim::dfsph::Solve,
) -> Vec<(&'static str, f64)> {
    vec![
        ("SOLVE", solve as u32 as f64),
        ("WALL_DENSITY", spec.wall_density as u32 as f64),
    ]
}

/// One kernel per DFSPH solve, indexed by `Solve as usize`.
pub(crate) struct PerSolve([crate::gpu::BoundKernel; 2]);

impl PerSolve {
    pub(crate) fn new(make: impl Fn(crate::sim::dfsph::Solve) -> crate::gpu::BoundKernel) -> Self {
        use crate::sim::dfsph::Solve;
        Self([make(Solve::Divergence), make(Solve::Density)])
    }

    /// Records `solve`'s kernel as an indirect dispatch (the counts dfsph_check writes).
    pub(crate) fn record_in(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        solve: crate::sim::dfsph::Solve,
        args: &wgpu::Buffer,
    ) {
        self.0[solve as usize].dispatch_indirect_in(pass, args);
    }
}
