// Composed in front of boundary_particles.wgsl for Akinci samples: they have no state of their
// own (the particle's pressure is mirrored), so nothing is bound.

fn wall_state_of(b: u32) -> WallState {
    return WallState(vec3<f32>(0.0), 0.0, 0.0, 0.0, 0.0, 0.0);
}
