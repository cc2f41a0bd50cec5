#import surface_tension
#import step_stats
#import gradient_correction
#import lib/boundary
#import lib/step_neighbours
#import lib/neighbour_densities
// Pressure force (paper eq. 7, spiky gradient) and the scene's viscosity method, summed over the
// 27 surrounding cells into an acceleration; for adaptive runs also the largest speed and
// acceleration the time_step pass reads.

override ALL_PAIRS: bool = false;
// 0: no viscosity (compiled out), 1: Müller (eq. 8, viscosity laplacian), 2: XSPH, 3: Monaghan's
// artificial viscosity.
override VISCOSITY: u32 = 1u;
// 0: Harada 2007 (the paper's eq. 7), 1: Monaghan's symmetric form. Both sums are kept times
// rho_i, so dividing by the density gives the acceleration. 2: none (DFSPH: its solves apply
// the pressure; this pass gives the other forces).
override PRESSURE_FORM: u32 = 0u;

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_ACCELERATION) var<storage, read_write> acceleration: array<vec4<f32>>;
@group(0) @binding(SLOT_NEIGHBOUR_VELOCITIES) var neighbour_velocities: texture_2d<f32>;

// Neighbour j's velocity, density and pressure from the neighbour textures. DFSPH's
// divergence solve changes the velocities after the sort, so there they come from the sorted
// buffer. The id is not there: the one use of it (coincident particles) reads it itself.
fn neighbour_state(j: u32, texel: vec2<u32>, position: vec3<f32>) -> Particle {
    var velocity: vec3<f32>;
    if (PRESSURE_FORM == 2u) {
        velocity = particles[j].velocity;
    } else {
        velocity = textureLoad(neighbour_velocities, texel, 0).xyz;
    }
    let state = textureLoad(neighbour_pressures, texel, 0);
    return Particle(position, 0u, velocity, state.x, state.y, 0.0, 0.0, 0u);
}

struct ForceSum {
    pressure: vec3<f32>,
    viscous: vec3<f32>,
    // Terms that are accelerations already (surface tension).
    direct: vec3<f32>,
}

fn add_pair(sum: ptr<function, ForceSum>, i: u32, pi: Particle, j: u32) {
    // Position first: most candidates are out of range and need nothing else.
    let texel = neighbour_texel(j);
    let xj = textureLoad(neighbour_positions, texel, 0).xyz;
    let r = separation(pi.position, xj);
    let r2 = dot(r, r);
    if (r2 >= params.h2) {
        return;
    }
    let pj = neighbour_state(j, texel, xj);
    let dist = sqrt(r2);
    var dir: vec3<f32>;
    if (dist > 1e-6 * params.h) {
        dir = r / dist;
    } else {
        dir = coincident_direction(pi.id, particles[j].id);
    }
    let m_over_rho = params.mass / pj.density;
    (*sum).direct += surface_tension_pair(i, j, pi, pj, r, max(dist, 1e-6 * params.h));
    if (PRESSURE_FORM == 2u) {
        // No pressure term.
    } else if (PRESSURE_FORM == 1u) {
        let weight = params.mass
            * (pi.pressure / pi.density + pi.density * pj.pressure / (pj.density * pj.density));
        // The whole term is corrected (it is linear in the gradient), so that without a
        // correction the sum is rounded exactly as it always was.
        (*sum).pressure += corrected_pair(i, j, weight * kernel_gradient(dist) * dir);
    } else {
        (*sum).pressure += corrected_pair(i, j, m_over_rho * 0.5 * (pi.pressure + pj.pressure) * kernel_gradient(dist) * dir);
    }
    if (VISCOSITY == 1u) {
        (*sum).viscous += m_over_rho * (pj.velocity - pi.velocity) * visc_laplacian(dist);
    } else if (VISCOSITY == 2u) {
        let rho_mean = 0.5 * (pi.density + pj.density);
        (*sum).viscous += params.mass / rho_mean * (pj.velocity - pi.velocity) * kernel_w(r2);
    } else if (VISCOSITY == 3u) {
        // Only approaching pairs: Pi_ij = -c mu_ij / rho_ij (alpha applied below), pushing i
        // away from j along the spiky gradient.
        let approach = dot(pi.velocity - pj.velocity, r);
        if (approach < 0.0) {
            let mu_ij = params.h * approach / (r2 + 0.01 * params.h2);
            let rho_mean = 0.5 * (pi.density + pj.density);
            let pi_ij = -params.speed_of_sound * mu_ij / rho_mean;
            (*sum).viscous += params.mass * pi_ij * kernel_gradient(dist) * dir;
        }
    }
}

// Pressure and viscous sums as an acceleration: mu / rho_i scales Müller's sum, epsilon / dt
// XSPH's (the velocity blend spread over one step), alpha the artificial viscosity's.
fn total_acceleration(sum: ForceSum, density: f32) -> vec3<f32> {
    let strength = params.viscosity_strength;
    if (VISCOSITY == 1u) {
        return (sum.pressure + strength * sum.viscous) / density;
    } else if (VISCOSITY == 2u) {
        return sum.pressure / density + strength / params.dt * sum.viscous;
    } else if (VISCOSITY == 3u) {
        return sum.pressure / density + strength * sum.viscous;
    }
    return sum.pressure / density;
}

// Particle i's acceleration from its neighbours and the walls, written to `acceleration`.
fn particle_acceleration(i: u32) -> vec3<f32> {
    let pi = particles[i];
    var sum = ForceSum(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    if (ALL_PAIRS) {
        for (var j = 0u; j < params.particle_count; j++) {
            if (j != i) {
                add_pair(&sum, i, pi, j);
            }
        }
    } else {
        let home = cell_coord(pi.position);
        var walk = step_neighbours(i, home);
        while (next_step_neighbour(&walk)) {
            let j = walk.index;
            if (j != i) {
                add_pair(&sum, i, pi, j);
            }
        }
    }
    let walls = boundary_acceleration(pi.position, pi.velocity, pi.density, select(pi.pressure, 0.0, PRESSURE_FORM == 2u));
    let a = total_acceleration(sum, pi.density)
        + (corrected_own(i, walls.pressure) + walls.friction)
        + sum.direct;
    acceleration[i] = vec4<f32>(a, 0.0);
    return a;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let a = particle_acceleration(i);
    // Adaptive runs: the step statistics (variants/step_stats_max.wgsl, or nothing).
    record_step_stats(length(particles[i].velocity), length(a + params.gravity));
}
