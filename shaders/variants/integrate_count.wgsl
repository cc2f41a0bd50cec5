// Composed into integrate with the grid search: the next step's counting sort, step 1 (as
// grid_count.wgsl), done where the new position is made, so that only the first step of a
// submission needs a grid_count pass of its own. The cell counts were cleared before this pass.

@group(0) @binding(SLOT_CELL_COUNT) var<storage, read_write> cell_count: array<atomic<u32>>;
@group(0) @binding(SLOT_PARTICLE_CELL) var<storage, read_write> particle_cell: array<u32>;
@group(0) @binding(SLOT_PARTICLE_RANK) var<storage, read_write> particle_rank: array<u32>;

fn count_into_cell(i: u32, x: vec3<f32>) {
    let cell = cell_index(cell_coord(x));
    particle_cell[i] = cell;
    particle_rank[i] = atomicAdd(&cell_count[cell], 1u);
}
