#import lib/boundary
#import clock
#import gradient_correction
// DFSPH (Bender & Koschier 2015), shared by its passes (dfsph_factor, dfsph_warm_start,
// dfsph_source, dfsph_correct, dfsph_check, dfsph_predict). Two gradients appear side by side,
// both pointing from j to i:
//   gD_ij = -grad_i W of the density kernel: the exact rate of change of the density we measure;
//   gF_ij = -grad_i W of the force kernel: the direction the pressure pushes.
// With the paper's kernels (KERNEL 0) they differ (poly6 and spiky), so the pressure is not the
// gradient of the compression it removes and feeds noise into a fluid at rest; with Wendland
// (KERNEL 1) they are one gradient (up to `[particles] gradient = "lattice"`'s scale).
// The Jacobi factor alpha_i = rho_i / (GF_i . GD_i + sum_j m^2 gF_ij . gD_ij) follows from them.
// A velocity correction with kappa is dv_i = dt sum_j m (kappa_i / rho_i + kappa_j / rho_j) gF_ij
// (+ dt kappa_i / rho_i sum_b psi_b gF_ib for the boundary), so p_i = rho_i kappa_i.

// 0: the divergence-free solve, 1: the constant-density solve.
override SOLVE: u32 = 1u;
// The impulse boundary's pseudo wall particles take part as static boundary samples.
override WALL_DENSITY: bool = false;

// src/sim/dfsph.rs `DfsphSettings`.
struct DfsphSettings {
    density_tolerance: f32,
    divergence_tolerance: f32,
    min_iterations: u32,
    max_iterations: u32,
    // One residual unit in the fixed-point sum: 2^31 / particle count, so the sum cannot overflow.
    residual_scale: f32,
    // Factor on the last step's kappa to start from (0: no warm start).
    warm_start: f32,
    dispatch_x: u32,
    dispatch_y: u32,
    // 1 / c^2 of a compliant constant-density constraint; 0: incompressible.
    compliance: f32,
    // The compliant iteration's relaxation (src/sim/dfsph.rs `COMPLIANT_RELAXATION`).
    relaxation: f32,
    // The workgroups of the walls' own pass (dfsph_walls), while a solve runs.
    wall_dispatch_x: u32,
    wall_dispatch_y: u32,
}

// src/sim/dfsph.rs `StepRecord`: what each solve of one step took.
struct StepRecord {
    divergence_iterations: u32,
    divergence_residual: f32,
    density_iterations: u32,
    density_residual: f32,
}

const LOG_CAPACITY: u32 = 4096u;

// src/sim/dfsph.rs `DfsphLog`: the running solve's state, then one record per step since the
// CPU last read (and cleared) the log.
struct DfsphLog {
    residual_sum: atomic<u32>,
    iterations: u32,
    done: u32,
    residual: f32,
    recorded: u32,
    not_converged_divergence: u32,
    not_converged_density: u32,
    // Solves that ran out of recorded iterations before they finished (DfsphCheck::Trimmed:
    // the host then redoes the frame with every iteration recorded).
    cut_short: u32,
    records: array<StepRecord, LOG_CAPACITY>,
}

@group(0) @binding(SLOT_DFSPH_SETTINGS) var<uniform> dfsph: DfsphSettings;

// The step a solve works with. The divergence solve's correction does not depend on it (dt
// cancels between kappa and the velocity change), so it uses the scene's largest step, which
// also scales its residual; the constant-density solve uses the step being taken.
fn solve_dt() -> f32 {
    if (SOLVE == 0u) {
        return params.dt;
    }
    return clock_dt();
}

// The wall guard as a contact constraint: integrate clamps positions into the box shrunk by
// wall_margin, so a particle on that plane cannot move into the wall. The solver keeps the
// velocities admissible (this projection after each change), so the densities it predicts
// are the ones the step produces; otherwise the fluid behind a wall layer would seem to
// decompress while the clamp squeezes it.
fn admissible_velocity(x: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    let lo = params.domain_min + vec3<f32>(params.wall_margin);
    let hi = params.domain_max - vec3<f32>(params.wall_margin);
    // Along a periodic axis there is no wall to stop at. Axis by axis, as the face contact:
    // lavapipe runs the boolean-vector form of such tests slower.
    var admissible = v;
    for (var axis = 0u; axis < 3u; axis++) {
        let into_low = x[axis] <= lo[axis] && v[axis] < 0.0;
        let into_high = x[axis] >= hi[axis] && v[axis] > 0.0;
        if (!PERIODIC[axis] && (into_low || into_high)) {
            admissible[axis] = 0.0;
        }
    }
    return admissible;
}

// A factor's denominator below this is treated as no neighbours: relative to one neighbour's
// largest term, so the cut does not depend on units (dfsph_factor, dfsph_walls).
fn factor_cut() -> f32 {
    if (KERNEL == 1u) {
        // Wendland's force gradient and density slope times r both peak at r = h / 4, where
        // r (1 - r / h)^3 = 27 h / 256.
        let peak = 27.0 * params.h / 256.0;
        return 1e-6 * params.mass * params.gradient_kernel_coef * peak * 20.0 * params.density_kernel_coef / params.h2 * peak;
    }
    let one = params.mass * params.gradient_kernel_coef * params.h2 * 6.0 * params.density_kernel_coef * params.h2 * params.h2 * params.h;
    return 1e-6 * one;
}

// -grad_i W(x_i - x_j) of the density kernel, r = x_i - x_j inside the support.
fn grad_density(r: vec3<f32>, r2: f32) -> vec3<f32> {
    return density_kernel_slope(r2) * r;
}

// -grad_i W of the force kernel; coincident particles get their pair's fixed direction (common.wgsl).
fn grad_force(r: vec3<f32>, dist: f32, id_i: u32, id_j: u32) -> vec3<f32> {
    var dir: vec3<f32>;
    if (dist > 1e-6 * params.h) {
        dir = r / dist;
    } else {
        dir = coincident_direction(id_i, id_j);
    }
    return kernel_gradient(dist) * dir;
}

// The static boundary's share: sum_b psi_b gF_ib and sum_b psi_b gD_ib, over the boundary
// particles (boundary_particles.wgsl) and, with the impulse boundary, the pseudo wall particles
// (one per wall within h, at the wall, with psi = wall_density_scale m, as in density.wgsl).
struct StaticGradients {
    force: vec3<f32>,
    density: vec3<f32>,
}

// The boundary particles' gradients b (boundary_gradients, or dfsph_factor's listing walk)
// with the impulse boundary's pseudo wall particles added.
fn with_wall_gradients(b: BoundaryGradients, x: vec3<f32>) -> StaticGradients {
    var g = StaticGradients(b.force, b.density);
    if (WALL_DENSITY) {
        let psi = params.wall_density_scale * params.mass;
        let periodic = PERIODIC;
        for (var axis = 0u; axis < 3u; axis++) {
            if (periodic[axis]) {
                continue;
            }
            let to_min = x[axis] - params.domain_min[axis];
            let to_max = params.domain_max[axis] - x[axis];
            var e = vec3<f32>(0.0);
            e[axis] = 1.0;
            if (to_min * to_min < params.h2 && to_min > 0.0) {
                let r = to_min * e;
                g.force += psi * kernel_gradient(to_min) * e;
                g.density += psi * grad_density(r, to_min * to_min);
            }
            if (to_max * to_max < params.h2 && to_max > 0.0) {
                let r = -to_max * e;
                g.force -= psi * kernel_gradient(to_max) * e;
                g.density += psi * grad_density(r, to_max * to_max);
            }
        }
    }
    return g;
}
