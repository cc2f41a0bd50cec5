// Composed into forces and the DFSPH passes without [gradient_correction]: the plain gradient.

fn corrected_pair(i: u32, j: u32, g: vec3<f32>) -> vec3<f32> {
    return g;
}

fn corrected_own(i: u32, g: vec3<f32>) -> vec3<f32> {
    return g;
}
