// Composed into integrate for fixed-step runs: the scene's fixed step; a frame is never
// reached early.

fn clock_dt() -> f32 {
    return params.dt;
}

fn clock_frame_remaining() -> f32 {
    return 1.0;
}
