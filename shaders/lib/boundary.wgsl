#import lib/neighbours
#import boundary
// What the boundary variants (variants/boundary_none.wgsl, variants/boundary_particles.wgsl)
// return, declared once for both.

// The boundary's accelerations on a fluid particle, kept apart so that the pressure's gradient
// can be corrected (gradient_correction_binding.wgsl) and the friction's not.
struct BoundaryForce {
    pressure: vec3<f32>,
    friction: vec3<f32>,
}

// DFSPH: sum_b psi_b (-grad W_force) and sum_b psi_b (-grad W_density) at x (dfsph_common.wgsl).
struct BoundaryGradients {
    force: vec3<f32>,
    density: vec3<f32>,
}

// One boundary sample's terms of the acceleration of a fluid particle: pressure, viscosity
// against the wall and the contact push (probes.wgsl sums them into an obstacle's force).
struct BoundaryPair {
    pressure: vec3<f32>,
    viscous: vec3<f32>,
    contact: vec3<f32>,
}
