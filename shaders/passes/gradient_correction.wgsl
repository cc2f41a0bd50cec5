#import lib/boundary
#import lib/neighbour_densities
// Kernel gradient correction (Bonet & Lok 1999): each particle's matrix
//   M_i = sum_j V_j grad_i W_ij (x) (x_j - x_i) = sum_j V_j |W'(r)| / r  r_ij r_ij^T
// over its fluid neighbours (V_j = m / rho_j) and boundary samples (V_b = psi_b / rho0), with the
// spiky gradient the pressure pushes along; L_i = M_i^-1, so that sum_j V_j (f_j - f_i) L_i
// grad W_ij is exact for a linear f. Where det M_i is under the scene's min_determinant (few or
// one-sided neighbours) the inverse would amplify noise: L_i is the identity there.

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_GRADIENT_CORRECTION) var<storage, read_write> correction: array<mat3x3<f32>>;

// M^-1 of a matrix with determinant det != 0, from the cross products of its columns.
fn inverse3(m: mat3x3<f32>, det: f32) -> mat3x3<f32> {
    let rows = mat3x3<f32>(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    return transpose(rows) * (1.0 / det);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let xi = particles[i].position;
    let home = cell_coord(xi);
    var m = boundary_correction_matrix(xi);
    var walk = walk_cells(home);
    while (next_neighbour(&walk)) {
        let j = walk.index;
        let r = separation(xi, neighbour_position(j));
        let r2 = dot(r, r);
        if (j == i || r2 >= params.h2 || r2 < 1e-12 * params.h2) {
            continue;
        }
        let rho_j = neighbour_density(j);
        m += correction_term(r, sqrt(r2), params.mass / rho_j);
    }
    let det = determinant(m);
    var l = mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0));
    if (det >= params.correction_min_determinant) {
        l = inverse3(m, det);
    }
    correction[i] = l;
}
