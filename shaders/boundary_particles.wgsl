// Boundary particles (Akinci et al. 2012), composed into density and forces when the scene's
// boundary is made of them. Samples are static, sorted once into the same grid as the fluid;
// w holds psi_b, the sample's effective mass rho0 * V_b.

@group(0) @binding(6) var<storage, read> boundary_start: array<u32>;
@group(0) @binding(7) var<storage, read> boundary_count: array<u32>;
@group(0) @binding(8) var<storage, read> boundary_samples: array<vec4<f32>>;

fn boundary_row(home: vec3<i32>, dy: i32, dz: i32) -> CellRange {
    let row = row_cells(home, dy, dz);
    if (!row.valid) {
        return CellRange(0u, 0u);
    }
    return CellRange(boundary_start[row.first], boundary_start[row.last] + boundary_count[row.last]);
}

// rho_i += sum_b psi_b W(x_i - x_b).
fn boundary_density(x: vec3<f32>) -> f32 {
    let home = cell_coord(x);
    var sum = 0.0;
    for (var dz = -cell_reach(); dz <= cell_reach(); dz++) {
        for (var dy = -cell_reach(); dy <= cell_reach(); dy++) {
            let range = boundary_row(home, dy, dz);
            for (var b = range.start; b < range.end; b++) {
                let s = boundary_samples[b];
                let r = x - s.xyz;
                sum += s.w * w_poly6(dot(r, r));
            }
        }
    }
    return sum;
}

// The boundary's accelerations on a fluid particle, kept apart so that the pressure's gradient
// can be corrected (gradient_correction_binding.wgsl) and the friction's not.
struct BoundaryForce {
    pressure: vec3<f32>,
    friction: vec3<f32>,
}

// pressure: -sum_b psi_b p_i / rho_i^2 grad W_ib; friction, a viscosity against walls at rest:
// boundary_friction * sum_b (psi_b / rho0) (0 - v_i) lap W_ib / rho_i.
fn boundary_acceleration(x: vec3<f32>, v: vec3<f32>, density: f32, pressure: f32) -> BoundaryForce {
    let home = cell_coord(x);
    var a = vec3<f32>(0.0);
    var friction = vec3<f32>(0.0);
    for (var dz = -cell_reach(); dz <= cell_reach(); dz++) {
        for (var dy = -cell_reach(); dy <= cell_reach(); dy++) {
            let range = boundary_row(home, dy, dz);
            for (var b = range.start; b < range.end; b++) {
                let s = boundary_samples[b];
                let r = x - s.xyz;
                let r2 = dot(r, r);
                if (r2 >= params.h2 || r2 < 1e-12 * params.h2) {
                    continue;
                }
                let dist = sqrt(r2);
                a += s.w * pressure / (density * density) * spiky_grad_magnitude(dist) * (r / dist);
                friction += s.w / params.rest_density * (-v) * visc_laplacian(dist);
            }
        }
    }
    return BoundaryForce(a, params.boundary_friction * friction / density);
}

// The boundary samples' share of the gradient correction matrix (gradient_correction.wgsl),
// each with the volume psi_b / rho0.
fn boundary_correction_matrix(x: vec3<f32>) -> mat3x3<f32> {
    let home = cell_coord(x);
    var m = mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var dz = -cell_reach(); dz <= cell_reach(); dz++) {
        for (var dy = -cell_reach(); dy <= cell_reach(); dy++) {
            let range = boundary_row(home, dy, dz);
            for (var b = range.start; b < range.end; b++) {
                let s = boundary_samples[b];
                let r = x - s.xyz;
                let r2 = dot(r, r);
                if (r2 >= params.h2 || r2 < 1e-12 * params.h2) {
                    continue;
                }
                m += correction_term(r, sqrt(r2), s.w / params.rest_density);
            }
        }
    }
    return m;
}

// DFSPH: sum_b psi_b (-grad W_spiky) and sum_b psi_b (-grad W_poly6) at x (dfsph_common.wgsl).
struct BoundaryGradients {
    force: vec3<f32>,
    density: vec3<f32>,
}

fn boundary_gradients(x: vec3<f32>) -> BoundaryGradients {
    let home = cell_coord(x);
    var g = BoundaryGradients(vec3<f32>(0.0), vec3<f32>(0.0));
    for (var dz = -cell_reach(); dz <= cell_reach(); dz++) {
        for (var dy = -cell_reach(); dy <= cell_reach(); dy++) {
            let range = boundary_row(home, dy, dz);
            for (var b = range.start; b < range.end; b++) {
                let s = boundary_samples[b];
                let r = x - s.xyz;
                let r2 = dot(r, r);
                if (r2 >= params.h2 || r2 < 1e-12 * params.h2) {
                    continue;
                }
                let dist = sqrt(r2);
                let d = params.h2 - r2;
                g.force += s.w * spiky_grad_magnitude(dist) * (r / dist);
                g.density += s.w * 6.0 * params.poly6_coef * d * d * r;
            }
        }
    }
    return g;
}
