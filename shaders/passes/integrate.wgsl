#import lib/common
#import periodic
#import clock
#import lib/face_contact
#import obstacles
#import registered_integrate
#import cell_count
// Gravity (when the scene has it), dummy walls' face contact, the settling phase's damping,
// symplectic Euler integration, the next step's cell counts,
// the periodic axes' wrap and the box clamp: for the impulse boundary the paper's collision (a
// particle that leaves the box, shrunk by wall_margin, is put back on it and its outward
// velocity reflected with damping); with particle walls the same clamp is a guard that should
// never act, and every particle it moves is counted (guard_events, read by the watchdog), with
// the lowest id among them, so a report can say where the walls failed. A domain without walls
// of its own has no clamp: a particle that leaves it is removed (parked, PARTICLE_REMOVED) and
// stays so; the watchdog counts the removed.

override GRAVITY: bool = true;
// Adaptive runs take the step size from the GPU clock (binding 4).
override ADAPTIVE: bool = false;
// The [damping] settling phase (its rate is zero once the phase is over).
override DAMPING: bool = false;
// DFSPH: dfsph_predict and the solves have advanced the velocity already; only move.
override VELOCITY_ADVANCED: bool = false;

@group(0) @binding(SLOT_SORTED) var<storage, read> sorted: array<Particle>;
@group(0) @binding(SLOT_ACCELERATION) var<storage, read> acceleration: array<vec4<f32>>;
@group(0) @binding(SLOT_PARTICLES) var<storage, read_write> integrated: array<Particle>;
struct GuardLog {
    count: atomic<u32>,
    // u32::MAX - the lowest id guarded since the last report (zero when none): the largest
    // wins whatever order the invocations run in, so the record is reproducible.
    lowest_id_inverted: atomic<u32>,
}

@group(0) @binding(SLOT_GUARD_EVENTS) var<storage, read_write> guard_events: GuardLog;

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
    if (is_removed(p)) {
        integrated[i] = p;
        count_into_cell(i, p.position);
        return;
    }
    var v = p.velocity;
    if (!VELOCITY_ADVANCED) {
        var a = acceleration[i].xyz;
        if (GRAVITY) {
            a += params.gravity;
        }
        // Dummy-particle walls' face contact (zero range for other boundaries).
        a += domain_face_contact(p.position) + obstacle_contact(p.position)
            + registered_acceleration(p.position);
        v += dt * a;
        if (DAMPING) {
            v *= exp(-params.damping_rate * dt);
        }
    }
    // The registered effects' velocity hooks (a damping zone's relaxation).
    v = registered_velocity(p.position, v, dt);
    var x = p.position + dt * v;

    if (any(PERIODIC)) {
        // Back into [min, max) along periodic axes (a particle moves far less than a period
        // per step).
        let period = select(vec3<f32>(1.0), params.period, PERIODIC);
        let below = PERIODIC & (x < params.domain_min);
        let above = PERIODIC & (x >= params.domain_max);
        x = select(x, x + period, below);
        x = select(x, x - period, above);
    }

    if (!DOMAIN_WALLS) {
        let left = !PERIODIC & ((x < params.domain_min) | (x > params.domain_max));
        if (any(left)) {
            p.flags |= PARTICLE_REMOVED;
            p.position = select(params.domain_min - vec3<f32>(parking_offset(p.id)), x, PERIODIC);
            p.velocity = vec3<f32>(0.0);
            integrated[i] = p;
            count_into_cell(i, p.position);
            return;
        }
    }

    let lo = select(params.domain_min + vec3<f32>(params.wall_margin), vec3<f32>(-3.4e38), PERIODIC);
    let hi = select(params.domain_max - vec3<f32>(params.wall_margin), vec3<f32>(3.4e38), PERIODIC);
    let outside = (x < lo) | (x > hi);
    let outward = ((x < lo) & (v < vec3<f32>(0.0))) | ((x > hi) & (v > vec3<f32>(0.0)));
    v = select(v, -params.restitution * v, outward);
    x = clamp(x, lo, hi);
    var guarded = any(outside);
    guarded = obstacle_guard(&x, &v) || guarded;
    // The registered effects' guards (`registered_integrate`, written by the composer).
    guarded = registered_guard(&x, &v) || guarded;
    if (guarded) {
        atomicAdd(&guard_events.count, 1u);
        atomicMax(&guard_events.lowest_id_inverted, 0xffffffffu - p.id);
    }

    p.position = x;
    p.velocity = v;
    integrated[i] = p;
    // The next step's cell counts (lib/cell_count.wgsl, or nothing without the grid search).
    count_into_cell(i, x);
}
