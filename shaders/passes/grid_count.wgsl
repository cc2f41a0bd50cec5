#import lib/common
#import lib/cell_count
// Counting sort, step 1, for the first step of a submission (lib/cell_count.wgsl; the later
// steps take the counts integrate made).

@group(0) @binding(SLOT_PARTICLES) var<storage, read> particles: array<Particle>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    count_into_cell(i, particles[i].position);
}
