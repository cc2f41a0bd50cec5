#import lib/dfsph_static_cache
// DFSPH: what the current velocities do to particle i's density, shared by dfsph_warm_start and
// dfsph_source (both declare `particles`):
//   D rho_i / Dt = sum_j m (v_j - v_i) . gD_ij - v_i . sum_b psi_b gD_ib,
// and the compression each solve removes: the divergence solve's D rho_i / Dt, the
// constant-density solve's rho_i + dt D rho_i / Dt - rho0 (either may be negative).

fn density_rate(i: u32) -> f32 {
    let xi = particles[i].position;
    let vi = particles[i].velocity;
    var rate = 0.0;
    let home = cell_coord(xi);
    var walk = step_neighbours(i, home);
    while (next_step_neighbour(&walk)) {
        let j = walk.index;
        let r = separation(xi, neighbour_position(j));
        let r2 = dot(r, r);
        if (j == i || r2 >= params.h2) {
            continue;
        }
        rate += params.mass * dot(particles[j].velocity - vi, grad_density(r, r2));
    }
    return rate - dot(vi, cached_static_gradients(i).density);
}

fn predicted_compression(i: u32) -> f32 {
    let rate = density_rate(i);
    if (SOLVE == 0u) {
        return rate;
    }
    return particles[i].density + solve_dt() * rate - params.rest_density;
}
