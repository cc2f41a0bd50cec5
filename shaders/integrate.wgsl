// Gravity (when the scene has it), the settling phase's damping, symplectic Euler integration and the paper's box boundary: a particle that leaves the
// box (shrunk by wall_margin) is put back on it and its outward velocity reflected with damping.

override GRAVITY: bool = true;
// Adaptive runs take the step size from the GPU clock (binding 4).
override ADAPTIVE: bool = false;
// The [damping] settling phase (its rate is zero once the phase is over).
override DAMPING: bool = false;
// DFSPH: dfsph_predict and the solves have advanced the velocity already; only move.
override VELOCITY_ADVANCED: bool = false;

@group(0) @binding(1) var<storage, read> sorted: array<Particle>;
@group(0) @binding(2) var<storage, read> acceleration: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> integrated: array<Particle>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    var dt = params.dt;
    if (ADAPTIVE) {
        dt = clock_dt();
    }
    var p = sorted[i];
    var v = p.velocity;
    if (!VELOCITY_ADVANCED) {
        var a = acceleration[i].xyz;
        if (GRAVITY) {
            a += params.gravity;
        }
        v += dt * a;
        if (DAMPING) {
            v *= exp(-params.damping_rate * dt);
        }
    }
    var x = p.position + dt * v;

    let lo = params.domain_min + vec3<f32>(params.wall_margin);
    let hi = params.domain_max - vec3<f32>(params.wall_margin);
    let outward = ((x < lo) & (v < vec3<f32>(0.0))) | ((x > hi) & (v > vec3<f32>(0.0)));
    v = select(v, -params.restitution * v, outward);
    x = clamp(x, lo, hi);
    obstacle_guard(&x, &v);

    p.position = x;
    p.velocity = v;
    integrated[i] = p;
}
