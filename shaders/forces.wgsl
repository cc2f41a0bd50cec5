// Pressure force (paper eq. 7, spiky gradient) and viscosity force (eq. 8, viscosity laplacian),
// summed over the 27 surrounding cells and divided by density into an acceleration.

override ALL_PAIRS: bool = false;

@group(0) @binding(1) var<storage, read> particles: array<Particle>;
@group(0) @binding(4) var<storage, read_write> acceleration: array<vec4<f32>>;

struct ForceSum {
    pressure: vec3<f32>,
    viscous: vec3<f32>,
}

fn add_pair(sum: ptr<function, ForceSum>, pi: Particle, j: u32) {
    // Position first: most candidates are out of range and need nothing else.
    let r = pi.position - particles[j].position;
    let r2 = dot(r, r);
    if (r2 >= params.h2) {
        return;
    }
    let pj = particles[j];
    let dist = sqrt(r2);
    var dir: vec3<f32>;
    if (dist > 1e-6 * params.h) {
        dir = r / dist;
    } else {
        dir = coincident_direction(pi.id, pj.id);
    }
    let m_over_rho = params.mass / pj.density;
    (*sum).pressure += m_over_rho * 0.5 * (pi.pressure + pj.pressure) * spiky_grad_magnitude(dist) * dir;
    (*sum).viscous += m_over_rho * (pj.velocity - pi.velocity) * visc_laplacian(dist);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let pi = particles[i];
    var sum = ForceSum(vec3<f32>(0.0), vec3<f32>(0.0));
    if (ALL_PAIRS) {
        for (var j = 0u; j < params.particle_count; j++) {
            if (j != i) {
                add_pair(&sum, pi, j);
            }
        }
    } else {
        let home = cell_coord(pi.position);
        for (var dz = -1; dz <= 1; dz++) {
            for (var dy = -1; dy <= 1; dy++) {
                let range = row_range(home, dy, dz);
                for (var j = range.start; j < range.end; j++) {
                    if (j != i) {
                        add_pair(&sum, pi, j);
                    }
                }
            }
        }
    }
    let force = sum.pressure + params.viscosity * sum.viscous;
    acceleration[i] = vec4<f32>(force / pi.density, 0.0);
}
