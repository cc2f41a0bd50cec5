#import lib/dfsph_static_cache
#import dfsph_walls_push
// DFSPH, one Jacobi iteration, step 2: the velocity correction of the kappa field the source
// step computed, dv_i = dt sum_j m (kappa_i / rho_i + kappa_j / rho_j) gF_ij
// + dt kappa_i / rho_i sum_b psi_b gF_ib; each particle adds its kappa to the solve's sum (the
// next step's warm start), and the constant-density solve's sum gives the pressure rho_i kappa_i.

@group(0) @binding(SLOT_SORTED) var<storage, read_write> particles: array<Particle>;
// (kappa_j, kappa_j / rho_j), written by dfsph_source (or the warm start).
@group(0) @binding(SLOT_DFSPH_KAPPA) var<storage, read> kappa: array<vec2<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    // Other threads read only positions here (and ids, for a coincident pair); velocities and
    // kappa sums are each thread's own.
    let xi = particles[i].position;
    let id_i = particles[i].id;
    let rho_i = particles[i].density;
    let ki = kappa[i].y;
    var push = vec3<f32>(0.0);
    let home = cell_coord(xi);
    var walk = step_neighbours(i, home);
    while (next_step_neighbour(&walk)) {
        let j = walk.index;
        let r = separation(xi, neighbour_position(j));
        let r2 = dot(r, r);
        if (j == i || r2 >= params.h2) {
            continue;
        }
        let kj = kappa[j].y;
        let dist = sqrt(r2);
        // Only a coincident pair's direction needs j's id (grad_force), so only it reads it.
        var id_j = 0u;
        if (dist <= 1e-6 * params.h) {
            id_j = particles[j].id;
        }
        push += params.mass * (ki + kj) * corrected_pair(i, j, grad_force(r, dist, id_i, id_j));
    }
    if (ki != 0.0) {
        push += ki * corrected_own(i, cached_static_gradients(i).force);
    }
    push += corrected_own(i, dfsph_walls_push(i, xi));
    let dt = solve_dt();
    particles[i].velocity = admissible_velocity(xi, particles[i].velocity + dt * push);
    if (SOLVE == 0u) {
        particles[i].kappa_divergence += kappa[i].x;
    } else {
        let sum = particles[i].kappa_density + kappa[i].x;
        particles[i].kappa_density = sum;
        particles[i].pressure = rho_i * sum;
    }
}
