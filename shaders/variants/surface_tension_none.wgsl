// Composed into forces when the scene has no surface tension: nothing to add.

fn surface_tension_pair(i: u32, j: u32, pi: Particle, pj: Particle, r: vec3<f32>, dist: f32) -> vec3<f32> {
    return vec3<f32>(0.0);
}
