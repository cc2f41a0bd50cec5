// Surface tension (Akinci et al. 2013), step 2, composed into forces when the scene names it:
// cohesion through the spline kernel C and a curvature term from the surface normals,
// a_i = -gamma sum_j K_ij (m_j C(r) (x_i - x_j)/r + (n_i - n_j)), K_ij = 2 rho0 / (rho_i + rho_j).

@group(0) @binding(SLOT_SURFACE_NORMALS) var<storage, read> normals: array<vec4<f32>>;

fn cohesion_kernel(r: f32) -> f32 {
    let h = params.h;
    let coef = 32.0 / (3.14159265 * pow(h, 9.0));
    let a = (h - r) * (h - r) * (h - r) * r * r * r;
    if (2.0 * r > h) {
        return coef * a;
    }
    let h3 = h * h * h;
    return coef * (2.0 * a - h3 * h3 / 64.0);
}

fn surface_tension_pair(i: u32, j: u32, pi: Particle, pj: Particle, r: vec3<f32>, dist: f32) -> vec3<f32> {
    let k = 2.0 * params.rest_density / (pi.density + pj.density);
    let cohesion = params.mass * cohesion_kernel(dist) * (r / dist);
    let curvature = normals[i].xyz - normals[j].xyz;
    return -params.surface_tension * k * (cohesion + curvature);
}
