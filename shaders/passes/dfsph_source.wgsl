#import lib/dfsph_rate
#import lib/dfsph_residual
// DFSPH, one Jacobi iteration, step 1: from the current velocities, each particle's predicted
// compression and the kappa that would remove it; the compression, relative to rho0, is summed
// into the solve's residual (a workgroup sum, then one fixed-point atomic add per workgroup).
//   divergence solve: d_i = max(D rho_i / Dt, 0), kappa_i = d_i alpha_i / dt, residual d_i dt / rho0;
//   density solve: s_i = max(rho_i + dt D rho_i / Dt - rho0, 0), kappa_i = s_i alpha_i / dt^2,
//   residual s_i / rho0; with a compliance (speed_of_sound), compliant_increment below;
// with D rho_i / Dt and the compressions from dfsph_rate.wgsl.

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_DFSPH_LOG) var<storage, read_write> log: DfsphLog;
@group(0) @binding(SLOT_DFSPH_FACTOR) var<storage, read> factor: array<f32>;
@group(0) @binding(SLOT_DFSPH_KAPPA) var<storage, read_write> kappa: array<vec2<f32>>;

// The compliant constant-density constraint rho* - rho0 = p / c^2 with p = rho_i K_i (K_i the
// kappa summed so far this step): a relaxed Jacobi step on either sign of its error e_i, the
// sum kept >= 0 (no tension), kappa_i = max(omega e_i alpha_i / (dt^2 + rho_i alpha_i / c^2), -K_i);
// the residual counts |e_i| / rho0 except where the particle rests at zero pressure while
// under-dense (the constraint is then met).
fn compliant_increment(i: u32, dt: f32, residual: ptr<function, f32>) -> f32 {
    let rho_i = particles[i].density;
    let sum = particles[i].kappa_density;
    let alpha = factor[i];
    let error = predicted_compression(i) - dfsph.compliance * rho_i * sum;
    let step = dfsph.relaxation * error * alpha / (dt * dt + dfsph.compliance * rho_i * alpha);
    let k = max(step, -sum);
    *residual = select(0.0, abs(error), sum + k > 0.0 || error > 0.0) / params.rest_density;
    return k;
}

// kappa_i beside kappa_i / rho_i, which the neighbours' corrections read.
fn kappa_entry(i: u32, k: f32) -> vec2<f32> {
    return vec2<f32>(k, k / particles[i].density);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lane: u32,
) {
    let i = linear_index(gid, nwg);
    var residual = 0.0;
    if (i < params.particle_count) {
        let dt = solve_dt();
        if (SOLVE == 1u && dfsph.compliance > 0.0) {
            kappa[i] = kappa_entry(i, compliant_increment(i, dt, &residual));
        } else {
            // Only compression is corrected: pressure never pulls.
            let c = max(predicted_compression(i), 0.0);
            var k = c * factor[i] / (dt * dt);
            residual = c / params.rest_density;
            if (SOLVE == 0u) {
                k = c * factor[i] / dt;
                residual = c * dt / params.rest_density;
            }
            kappa[i] = kappa_entry(i, k);
        }
    }
    add_residual(lane, residual);
}
