// Adaptive time step, step 1: the largest speed and the largest acceleration (gravity included)
// over all particles, reduced per workgroup, then one atomic max per workgroup. Non-negative
// floats order like their bit patterns, so atomicMax on u32 works.

@group(0) @binding(1) var<storage, read> sorted: array<Particle>;
@group(0) @binding(2) var<storage, read> acceleration: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> stats: array<atomic<u32>, 2>;

var<workgroup> speeds: array<f32, WORKGROUP_SIZE>;
var<workgroup> accels: array<f32, WORKGROUP_SIZE>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lane: u32,
) {
    let i = linear_index(gid, nwg);
    var speed = 0.0;
    var accel = 0.0;
    if (i < params.particle_count) {
        speed = length(sorted[i].velocity);
        accel = length(acceleration[i].xyz + params.gravity);
    }
    speeds[lane] = speed;
    accels[lane] = accel;
    workgroupBarrier();
    for (var stride = WORKGROUP_SIZE / 2u; stride > 0u; stride = stride / 2u) {
        if (lane < stride) {
            speeds[lane] = max(speeds[lane], speeds[lane + stride]);
            accels[lane] = max(accels[lane], accels[lane + stride]);
        }
        workgroupBarrier();
    }
    if (lane == 0u) {
        atomicMax(&stats[0], bitcast<u32>(speeds[0]));
        atomicMax(&stats[1], bitcast<u32>(accels[0]));
    }
}
