// Composed into integrate for fixed-step runs: never called (ADAPTIVE is false).

fn clock_dt() -> f32 {
    return params.dt;
}
