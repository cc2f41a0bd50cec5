#import lib/dfsph_common
#import step_neighbour_capacity
#import lib/dfsph_residual
#import lib/neighbour_positions
// DFSPH's walls with their own pressure: every lattice boundary sample w is a wall particle
// whose density is measured as a fluid particle's would be in its place, its own and its wall
// neighbours' share being the constant that makes up rho0 at rest:
//   rho_w = rho0 + sum_f m W_wf - R_w, R_w = the fluid share a resting lattice filling the
//   domain gives it (the buffer holds sigma_w = rho0 / R_w; 0: it never pushes),
// held to rho0 as a fluid particle's is. Its compression is the fluid's, not scaled up by a
// small share: a sample deep in the wall is no stiffer than one at the face. Its stiffness
// kappa_w pushes the fluid off, dv_f = dt psi_w kappa_w / rho_w gF_fw (dfsph_walls_push in
// dfsph_correct), so a wall pair counts both sides' pressure as a fluid pair does. Walls do
// not move, so their factor is
//   alpha_w = rho_w / (psi_w m sum_f gF_wf . gD_wf).
// WALL_STAGE 0 (after dfsph_factor, once a step): rho_w and alpha_w;
// WALL_STAGE 2 (at each solve's start, before its warm start is applied): kappa_w and the sum
//   restart from zero, so the other solve's last kappa_w does not push again;
// WALL_STAGE 1 (after dfsph_source, each iteration): kappa_w from the predicted compression,
//   D rho_w / Dt = sum_f m v_f . gD_wf, as dfsph_source does for the fluid, relaxed by
//   WALL_RELAXATION, and the wall's compression added to the solve's residual.
// Each wall's first vec4 holds (sigma_w, rho_w, alpha_w, its fluid neighbours at the step's
// start); its second (kappa_w this iteration, the density solve's sum (the compliant
// constraint reads it), 0, 0), both restarting from zero in each solve (a warm start from the
// last step's, as the fluid's, took more iterations). Stage 0 also lists the fluid neighbours
// in the walk's order, and stage 1 reads the list (the same sums in the same order) unless the
// wall has more than it holds.

override WALL_STAGE: u32 = 0u;
// Half: a fluid particle next to a wall removes its own compression with its own stiffness too,
// so an unrelaxed wall would remove it twice (the Jacobi iterations then diverge).
const WALL_RELAXATION: f32 = 0.5;

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_DFSPH_LOG) var<storage, read_write> log: DfsphLog;
@group(0) @binding(SLOT_DFSPH_WALLS) var<storage, read_write> walls: array<vec4<f32>>;
@group(0) @binding(SLOT_DFSPH_WALL_FLUID) var<storage, read_write> wall_fluid: array<u32>;

// Wall b's density and factor (WALL_STAGE 0), or its stiffness for this iteration, returning
// its compression relative to rho0 as the fluid's residual counts it (WALL_STAGE 1).
fn wall_stage(b: u32) -> f32 {
    let sample = boundary_samples[b];
    let sigma = walls[2u * b].x;
    if (sigma <= 0.0) {
        return 0.0;
    }
    // A wall with no fluid within h at the step's start has none in any iteration (the solves
    // move no particle): its stiffness stays zero and it adds nothing to the residual.
    if (WALL_STAGE == 1u && walls[2u * b].w == 0.0) {
        return 0.0;
    }
    let m = params.mass;
    var near = 0.0;
    var weight = 0.0;
    var pairs = 0.0;
    var rate = 0.0;
    let first = b * STEP_NEIGHBOUR_CAPACITY;
    let listed = walls[2u * b].w;
    if (WALL_STAGE == 1u && listed <= f32(STEP_NEIGHBOUR_CAPACITY)) {
        let end = first + u32(listed);
        for (var k = first; k < end; k += 1u) {
            let j = wall_fluid[k];
            let r = separation(sample.xyz, neighbour_position(j));
            rate += dot(particles[j].velocity, grad_density(r, dot(r, r)));
        }
    } else {
        var walk = walk_cells(cell_coord(sample.xyz));
        while (next_neighbour(&walk)) {
            let j = walk.index;
            let r = separation(sample.xyz, neighbour_position(j));
            let r2 = dot(r, r);
            if (r2 >= params.h2 || r2 < 1e-12 * params.h2) {
                continue;
            }
            let gd = grad_density(r, r2);
            if (WALL_STAGE == 0u) {
                let dist = sqrt(r2);
                if (near < f32(STEP_NEIGHBOUR_CAPACITY)) {
                    wall_fluid[first + u32(near)] = j;
                }
                near += 1.0;
                weight += kernel_w(r2);
                pairs += dot(kernel_gradient(dist) * (r / dist), gd);
            } else {
                rate += dot(particles[j].velocity, gd);
            }
        }
    }
    if (WALL_STAGE == 0u) {
        let density = params.rest_density + (sigma * m * weight - params.rest_density) / sigma;
        let denominator = sample.w * m * pairs;
        let alpha = select(0.0, density / denominator, denominator > factor_cut());
        walls[2u * b] = vec4<f32>(sigma, max(density, 1e-6 * params.rest_density), alpha, near);
        return 0.0;
    }
    rate *= m;
    let state = walls[2u * b];
    let density = state.y;
    let alpha = state.z;
    let dt = solve_dt();
    var solved = walls[2u * b + 1u];
    var kappa = 0.0;
    var residual = 0.0;
    if (SOLVE == 0u) {
        let c = max(rate, 0.0);
        kappa = WALL_RELAXATION * c * alpha / dt;
        residual = c * dt / params.rest_density;
    } else if (dfsph.compliance > 0.0) {
        let sum = solved.y;
        let error = density + dt * rate - params.rest_density - dfsph.compliance * density * sum;
        let step = WALL_RELAXATION * dfsph.relaxation * error * alpha / (dt * dt + dfsph.compliance * density * alpha);
        kappa = max(step, -sum);
        solved.y = sum + kappa;
        residual = select(0.0, abs(error), solved.y > 0.0 || error > 0.0) / params.rest_density;
    } else {
        let c = max(density + dt * rate - params.rest_density, 0.0);
        kappa = WALL_RELAXATION * c * alpha / (dt * dt);
        solved.y += kappa;
        residual = c / params.rest_density;
    }
    solved.x = kappa;
    walls[2u * b + 1u] = solved;
    return residual;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lane: u32,
) {
    let b = linear_index(gid, nwg);
    if (WALL_STAGE == 2u) {
        if (b < boundary_sample_count()) {
            walls[2u * b + 1u] = vec4<f32>(0.0);
        }
        return;
    }
    // The iterations' dispatch is indirect: the convergence check gives it no workgroups once
    // the solve is done.
    var residual = 0.0;
    if (b < boundary_sample_count()) {
        residual = wall_stage(b);
    }
    if (WALL_STAGE == 0u) {
        return;
    }
    // Summed into the fluid's residual, so a solve ends only once the walls are met too.
    add_residual(lane, residual);
}
