// Composed into forces for adaptive runs: the largest speed and the largest acceleration (gravity
// included) over all particles, for the time_step pass. Non-negative floats order like their bit
// patterns, so atomicMax on u32 works. Forces has both values at hand, so no pass of its own
// reads them again; and no workgroup reduction either, whose barriers slow the force loop on CPU
// adapters: a lane takes part only while its value is above the largest recorded so far, which
// after the first few lanes of a step almost none is.

@group(0) @binding(SLOT_STEP_STATS) var<storage, read_write> stats: array<atomic<u32>, 2>;

fn record_step_stats(speed: f32, accel: f32) {
    let speed_bits = bitcast<u32>(speed);
    if (speed_bits > atomicLoad(&stats[0])) {
        atomicMax(&stats[0], speed_bits);
    }
    let accel_bits = bitcast<u32>(accel);
    if (accel_bits > atomicLoad(&stats[1])) {
        atomicMax(&stats[1], accel_bits);
    }
}
