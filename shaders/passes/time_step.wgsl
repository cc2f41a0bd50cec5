#import lib/common
// Adaptive time step, step 2 (one thread): dt from the CFL, force and viscous conditions,
// between min_dt and the scene's dt, shortened so the step lands exactly on the next output
// frame. The clock then advances; once the frame is reached dt is 0 and later steps stand still.

@group(0) @binding(SLOT_STEP_STATS) var<storage, read> stats: array<u32, 2>;
@group(0) @binding(SLOT_CLOCK) var<storage, read_write> clock: Clock;

fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

@compute @workgroup_size(1)
fn main() {
    let v_max = bitcast<f32>(stats[0]);
    let a_max = bitcast<f32>(stats[1]);
    if (!(finite(v_max) && finite(a_max))) {
        // A non-finite state cannot be stepped out of: end the frame at once (the remaining
        // steps stand still), so the watchdog reports it now rather than after a frame of
        // min_dt steps.
        clock.time = clock.frame_end;
        clock.dt = 0.0;
        return;
    }
    var dt = min(params.dt, params.cfl * params.h / (params.eos_speed_of_sound + v_max));
    if (a_max > 0.0) {
        dt = min(dt, params.force_factor * sqrt(params.h / a_max));
    }
    dt = min(dt, params.viscous_dt_limit);
    dt = max(dt, params.min_dt);
    let remaining = clock.frame_end - clock.time;
    var lands = false;
    if (remaining <= 0.0) {
        dt = 0.0;
    } else if (remaining <= dt * 1.0001) {
        dt = remaining;
        lands = true;
    } else if (remaining < 2.0 * dt) {
        // Two even steps rather than a full one and a sliver.
        dt = 0.5 * remaining;
    }
    if (dt > 0.0) {
        clock.time = select(clock.time + dt, clock.frame_end, lands);
        clock.steps = clock.steps + 1u;
        clock.dt_min = min(clock.dt_min, dt);
        clock.dt_max = max(clock.dt_max, dt);
    }
    clock.dt = dt;
}
