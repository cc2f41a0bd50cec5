// Boundary particles (Akinci et al. 2012), composed into density and forces when the scene's
// boundary is made of them. Samples are static, sorted once into the same grid as the fluid;
// w holds psi_b, the sample's effective mass rho0 * V_b.

@group(0) @binding(6) var<storage, read> boundary_start: array<u32>;
@group(0) @binding(7) var<storage, read> boundary_count: array<u32>;
@group(0) @binding(8) var<storage, read> boundary_samples: array<vec4<f32>>;

fn boundary_row(home: vec3<i32>, dy: i32, dz: i32) -> CellRange {
    let y = home.y + dy;
    let z = home.z + dz;
    let dims = vec3<i32>(params.grid_dims);
    if (y < 0 || y >= dims.y || z < 0 || z >= dims.z) {
        return CellRange(0u, 0u);
    }
    let first = cell_index(vec3<i32>(max(home.x - 1, 0), y, z));
    let last = cell_index(vec3<i32>(min(home.x + 1, dims.x - 1), y, z));
    return CellRange(boundary_start[first], boundary_start[last] + boundary_count[last]);
}

// rho_i += sum_b psi_b W(x_i - x_b).
fn boundary_density(x: vec3<f32>) -> f32 {
    let home = cell_coord(x);
    var sum = 0.0;
    for (var dz = -1; dz <= 1; dz++) {
        for (var dy = -1; dy <= 1; dy++) {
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

// a_i += -sum_b psi_b p_i / rho_i^2 grad W_ib (pressure), plus friction as a viscosity against
// walls at rest: boundary_friction * sum_b (psi_b / rho0) (0 - v_i) lap W_ib / rho_i.
fn boundary_acceleration(x: vec3<f32>, v: vec3<f32>, density: f32, pressure: f32) -> vec3<f32> {
    let home = cell_coord(x);
    var a = vec3<f32>(0.0);
    var friction = vec3<f32>(0.0);
    for (var dz = -1; dz <= 1; dz++) {
        for (var dy = -1; dy <= 1; dy++) {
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
    return a + params.boundary_friction * friction / density;
}
