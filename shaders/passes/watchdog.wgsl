#import lib/reduce_max
// Health check after each output frame, reduced on the GPU so only a 64-byte report comes back:
// how many particles hold a non-finite value, how many are more than a kernel radius outside
// the domain, the smallest id among them, and the largest speed and density of the rest; and
// the guard events integrate counted over the frame's steps, with the lowest id it moved and
// where that particle is now; and how many particles have been removed (left a domain without
// walls), which are not checked.

struct Report {
    non_finite: atomic<u32>,
    outside: atomic<u32>,
    first_bad: atomic<u32>,
    max_speed_bits: atomic<u32>,
    max_density_bits: atomic<u32>,
    guard_events: atomic<u32>,
    guard_lowest_id: u32,
    guard_lowest_position: array<f32, 3>,
    guard_lowest_speed: f32,
    // Particles removed so far (left a domain without walls): parked, not checked.
    removed: atomic<u32>,
    _pad: array<u32, 4>,
}

// integrate's record, read after the frame's steps.
struct GuardLog {
    count: u32,
    lowest_id_inverted: u32,
}

@group(0) @binding(SLOT_PARTICLES) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_WATCHDOG_REPORT) var<storage, read_write> report: Report;
@group(0) @binding(SLOT_GUARD_EVENTS) var<storage, read> guard_events: GuardLog;

// WGSL has no isnan/isinf, and x != x may be folded away: test the exponent bits.
fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

fn finite3(v: vec3<f32>) -> bool {
    return finite(v.x) && finite(v.y) && finite(v.z);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lane: u32,
) {
    let i = linear_index(gid, nwg);
    if (i == 0u) {
        atomicStore(&report.guard_events, guard_events.count);
        report.guard_lowest_id = 0xffffffffu - guard_events.lowest_id_inverted;
    }
    var speed = 0.0;
    var density = 0.0;
    if (i < params.particle_count && is_removed(particles[i])) {
        atomicAdd(&report.removed, 1u);
    } else if (i < params.particle_count) {
        let p = particles[i];
        let ok = finite3(p.position) && finite3(p.velocity) && finite(p.density)
            && finite(p.pressure);
        let reach = vec3<f32>(params.h);
        let outside = any(p.position < params.domain_min - reach)
            || any(p.position > params.domain_max + reach);
        // One particle has the lowest guarded id: its invocation alone writes where it is.
        if (guard_events.count > 0u && p.id == 0xffffffffu - guard_events.lowest_id_inverted) {
            report.guard_lowest_position = array<f32, 3>(p.position.x, p.position.y, p.position.z);
            report.guard_lowest_speed = length(p.velocity);
        }
        if (!ok) {
            atomicAdd(&report.non_finite, 1u);
            atomicMin(&report.first_bad, p.id);
        } else if (outside) {
            atomicAdd(&report.outside, 1u);
            atomicMin(&report.first_bad, p.id);
        } else {
            speed = length(p.velocity);
            density = max(p.density, 0.0);
        }
    }
    let largest = reduce_max2(lane, speed, density);
    if (lane == 0u) {
        // Non-negative floats order like their bit patterns.
        atomicMax(&report.max_speed_bits, bitcast<u32>(largest.x));
        atomicMax(&report.max_density_bits, bitcast<u32>(largest.y));
    }
}
