#import lib/dfsph_common
// DFSPH: the non-pressure forces (viscosity, surface tension, boundary friction; forces.wgsl
// without its pressure term), gravity and the settling damping advance the velocity before the
// constant-density solve corrects it (kept admissible at the wall guard, dfsph_common.wgsl);
// integrate then only moves the particles.

override GRAVITY: bool = true;
override DAMPING: bool = false;

@group(0) @binding(SLOT_SORTED) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(SLOT_ACCELERATION) var<storage, read> acceleration: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let dt = clock_dt();
    var a = acceleration[i].xyz;
    if (GRAVITY) {
        a += params.gravity;
    }
    var v = particles[i].velocity + dt * a;
    if (DAMPING) {
        v *= exp(-params.damping_rate * dt);
    }
    particles[i].velocity = admissible_velocity(particles[i].position, v);
}
