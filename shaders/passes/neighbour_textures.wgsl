#import lib/common
#import lib/neighbour_textures
// After the sort: each sorted particle's position and velocity into the neighbour textures
// (lib/neighbour_textures.wgsl), which density and forces gather neighbours from.

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_NEIGHBOUR_POSITIONS) var positions: texture_storage_2d<rgba32float, write>;
@group(0) @binding(SLOT_NEIGHBOUR_VELOCITIES) var velocities: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let p = particles[i];
    let texel = neighbour_texel(i);
    textureStore(positions, texel, vec4<f32>(p.position, 0.0));
    textureStore(velocities, texel, vec4<f32>(p.velocity, 0.0));
}
