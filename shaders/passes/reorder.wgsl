#import lib/common
// Counting sort, step 3: each particle moves to its cell's start plus its rank.

@group(0) @binding(SLOT_PARTICLES) var<storage, read> unsorted: array<Particle>;
@group(0) @binding(SLOT_CELL_START) var<storage, read> cell_start: array<u32>;
@group(0) @binding(SLOT_PARTICLE_CELL) var<storage, read> particle_cell: array<u32>;
@group(0) @binding(SLOT_PARTICLE_RANK) var<storage, read> particle_rank: array<u32>;
@group(0) @binding(SLOT_SORTED) var<storage, read_write> sorted: array<Particle>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    sorted[cell_start[particle_cell[i]] + particle_rank[i]] = unsorted[i];
}
