#import lib/dfsph_common
// DFSPH warm start: the solve begins by applying a share of the kappa this particle's solve
// summed in the last step (dfsph_correct then adds it back into the sum), and the sum restarts.

@group(0) @binding(SLOT_SORTED) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(SLOT_DFSPH_KAPPA) var<storage, read_write> kappa: array<vec2<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    var k: f32;
    if (SOLVE == 0u) {
        k = dfsph.warm_start * particles[i].kappa_divergence;
        particles[i].kappa_divergence = 0.0;
    } else {
        k = dfsph.warm_start * particles[i].kappa_density;
        particles[i].kappa_density = 0.0;
    }
    // Beside it kappa_i / rho_i, which the neighbours' corrections read.
    kappa[i] = vec2<f32>(k, k / particles[i].density);
}
