#import lib/neighbours
#import lib/neighbour_densities
// Surface tension (Akinci et al. 2013), step 1: each particle's surface normal, the scaled
// gradient of the smoothed colour field, n_i = h sum_j m / rho_j grad W(x_i - x_j). It is
// near zero inside the fluid and points outwards at the surface.

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_SURFACE_NORMALS) var<storage, read_write> normals: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let xi = particles[i].position;
    let home = cell_coord(xi);
    var n = vec3<f32>(0.0);
    var walk = walk_cells(home);
    while (next_neighbour(&walk)) {
        let j = walk.index;
        let r = separation(xi, neighbour_position(j));
        let r2 = dot(r, r);
        if (j == i || r2 >= params.h2) {
            continue;
        }
        let rho_j = neighbour_density(j);
        n += params.mass / rho_j * (-density_kernel_slope(r2)) * r;
    }
    // The colour field rises into the fluid; its negative gradient points out of it.
    normals[i] = vec4<f32>(-params.h * n, 0.0);
}
