#import lib/common
// Counting sort, step 1 (Hoetzlein 2014): a particle finds its cell and takes a slot in it with
// an atomic add; the returned old count is its rank inside the cell. Used by grid_count and, for
// the next step, by integrate where it makes the new position (with the grid search), so only a
// submission's first step needs a grid_count pass. The counts were cleared before either pass.

@group(0) @binding(SLOT_CELL_COUNT) var<storage, read_write> cell_count: array<atomic<u32>>;
@group(0) @binding(SLOT_PARTICLE_CELL) var<storage, read_write> particle_cell: array<u32>;
@group(0) @binding(SLOT_PARTICLE_RANK) var<storage, read_write> particle_rank: array<u32>;

fn count_into_cell(i: u32, x: vec3<f32>) {
    let cell = cell_index(cell_coord(x));
    particle_cell[i] = cell;
    particle_rank[i] = atomicAdd(&cell_count[cell], 1u);
}
