#import lib/dfsph_common
#import lib/step_neighbours
#import lib/neighbour_positions
#import dfsph_walls_list
// DFSPH factor alpha_i = rho_i / (GF_i . GD_i + sum_j m^2 gF_ij . gD_ij), with GF_i and GD_i the
// summed force and density gradients of fluid and static boundary (dfsph_common.wgsl). A
// particle with (almost) no neighbours gets 0: nothing to correct against.

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_DFSPH_FACTOR) var<storage, read_write> factor: array<f32>;
@group(0) @binding(SLOT_DFSPH_STATIC_GRADIENTS) var<storage, read_write> static_cache: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let pi = particles[i];
    let m = params.mass;
    var grad_f = vec3<f32>(0.0);
    var grad_d = vec3<f32>(0.0);
    var pairs = 0.0;
    let home = cell_coord(pi.position);
    var walk = step_neighbours(i, home);
    while (next_step_neighbour(&walk)) {
        let j = walk.index;
        let r = separation(pi.position, neighbour_position(j));
        let r2 = dot(r, r);
        if (j == i || r2 >= params.h2) {
            continue;
        }
        let g = grad_force(r, sqrt(r2), pi.id, particles[j].id);
        let gd = m * grad_density(r, r2);
        grad_f += m * corrected_pair(i, j, g);
        grad_d += gd;
        // kappa_i moves j along the gradient j's sum gives the pair.
        pairs += dot(m * corrected_pair(j, i, g), gd);
    }
    // With DFSPH walls of their own pressure the same walk lists them for the solves.
    let walls = with_wall_gradients(listed_boundary_gradients(i, pi.position), pi.position);
    // Kept for the step's solves, during which no particle moves.
    static_cache[2u * i] = vec4<f32>(walls.force, 0.0);
    static_cache[2u * i + 1u] = vec4<f32>(walls.density, 0.0);
    let denominator = dot(grad_f + corrected_own(i, walls.force), grad_d + walls.density) + pairs;
    factor[i] = select(0.0, pi.density / denominator, denominator > factor_cut());
}
