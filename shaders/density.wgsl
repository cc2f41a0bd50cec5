// Density (paper eq. 4, W_poly6) over the 27 surrounding cells, plus the paper's pseudo wall
// particle (section 3.1.4) when the boundary is the impulse one, or the boundary particles'
// density; then pressure from the selected
// equation of state.

// 0: Yan et al. 2009 (eq. 6), 1: ideal gas (eq. 5), 2: Tait, p = B((rho/rho0)^7 - 1);
// 3: DFSPH, no equation of state (its solves set the pressure).
override EOS: u32 = 0u;
// The paper's ablation: search all particles instead of the grid.
override ALL_PAIRS: bool = false;
// The impulse boundary's pseudo wall particle.
override WALL_DENSITY: bool = true;

@group(0) @binding(1) var<storage, read_write> particles: array<Particle>;

// One pseudo wall particle per wall within the kernel radius, weighted by wall_density_scale.
fn wall_density(x: vec3<f32>) -> f32 {
    let to_min = x - params.domain_min;
    let to_max = params.domain_max - x;
    var w = 0.0;
    for (var axis = 0u; axis < 3u; axis++) {
        w += kernel_w(to_min[axis] * to_min[axis]);
        w += kernel_w(to_max[axis] * to_max[axis]);
    }
    return params.wall_density_scale * params.mass * w;
}

fn pressure_of(density: f32) -> f32 {
    var p: f32;
    if (EOS == 1u) {
        p = params.stiffness * (density - params.rest_density);
    } else if (EOS == 2u) {
        let ratio = density / params.rest_density;
        let r2 = ratio * ratio;
        p = params.stiffness * (r2 * r2 * r2 * ratio - 1.0);
    } else {
        let ratio = density / params.rest_density;
        p = params.stiffness * (ratio * ratio * ratio - 1.0);
    }
    if (params.clamp_negative_pressure != 0u) {
        p = max(p, 0.0);
    }
    return p;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let xi = particles[i].position;
    var sum = 0.0;
    if (ALL_PAIRS) {
        for (var j = 0u; j < params.particle_count; j++) {
            let r = separation(xi, particles[j].position);
            sum += kernel_w(dot(r, r));
        }
    } else {
        let home = cell_coord(xi);
        for (var dz = -cell_reach(); dz <= cell_reach(); dz++) {
            for (var dy = -cell_reach(); dy <= cell_reach(); dy++) {
                for (var part = 0u; part < ROW_PARTS; part++) {
                    let range = row_range(home, dy, dz, part);
                    for (var j = range.start; j < range.end; j++) {
                        let r = separation(xi, particles[j].position);
                        sum += kernel_w(dot(r, r));
                    }
                }
            }
        }
    }
    var density = params.mass * sum + boundary_density(xi);
    if (WALL_DENSITY) {
        density += wall_density(xi);
    }
    particles[i].density = density;
    if (EOS != 3u) {
        particles[i].pressure = pressure_of(density);
    }
}
