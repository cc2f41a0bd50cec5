// Composed into forces for fixed steps: no step statistics.

fn record_step_stats(speed: f32, accel: f32) {}
