// DFSPH walls with their own pressure (dfsph_walls.wgsl): what their stiffness does to fluid
// particle i, sum_w psi_w kappa_w / rho_w gF_iw, composed into dfsph_correct.

@group(0) @binding(SLOT_DFSPH_WALLS) var<storage, read> dfsph_walls: array<vec4<f32>>;

fn dfsph_walls_push(x: vec3<f32>) -> vec3<f32> {
    var push = vec3<f32>(0.0);
    var walk = walk_cells(cell_coord(x));
    while (next_boundary_sample(&walk)) {
        let b = walk.index;
        let kappa = dfsph_walls[2u * b + 1u].x;
        if (kappa == 0.0) {
            continue;
        }
        let s = boundary_samples[b];
        let r = separation(x, s.xyz);
        let r2 = dot(r, r);
        if (r2 >= params.h2 || r2 < 1e-12 * params.h2) {
            continue;
        }
        let dist = sqrt(r2);
        push += s.w * kappa / dfsph_walls[2u * b].y * kernel_gradient(dist) * (r / dist);
    }
    return push;
}
