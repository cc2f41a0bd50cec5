#import lib/common
#import lib/neighbour_textures
// Deterministic order: the atomic count leaves particles in arbitrary order inside a cell, which
// changes float sums from run to run. One thread per cell insertion-sorts its run of the sorted
// buffer by particle id (cells hold a few dozen particles at most), then writes the run's
// positions and velocities into the neighbour textures (lib/neighbour_textures.wgsl) that density
// and forces gather neighbours from: one dispatch fewer a step than a pass of its own.

@group(0) @binding(SLOT_SORTED) var<storage, read_write> sorted: array<Particle>;
@group(0) @binding(SLOT_CELL_START) var<storage, read> cell_start: array<u32>;
@group(0) @binding(SLOT_CELL_COUNT) var<storage, read> cell_count: array<u32>;
@group(0) @binding(SLOT_NEIGHBOUR_POSITIONS) var positions: texture_storage_2d<rgba32float, write>;
@group(0) @binding(SLOT_NEIGHBOUR_VELOCITIES) var velocities: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let cell = linear_index(gid, nwg);
    if (cell >= params.cell_count) {
        return;
    }
    let start = cell_start[cell];
    let end = start + cell_count[cell];
    for (var k = start + 1u; k < end; k++) {
        let p = sorted[k];
        var m = k;
        while (m > start && sorted[m - 1u].id > p.id) {
            sorted[m] = sorted[m - 1u];
            m = m - 1u;
        }
        sorted[m] = p;
    }
    for (var k = start; k < end; k++) {
        let p = sorted[k];
        let texel = neighbour_texel(k);
        textureStore(positions, texel, vec4<f32>(p.position, 0.0));
        textureStore(velocities, texel, vec4<f32>(p.velocity, 0.0));
    }
}
