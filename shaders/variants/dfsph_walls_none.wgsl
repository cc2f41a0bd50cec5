// DFSPH walls that mirror the fluid's pressure: no pressure of their own to apply.

fn dfsph_walls_push(i: u32, x: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(0.0);
}
