#import lib/dfsph_common
// DFSPH convergence on the GPU (one thread), so a solve needs no read-back: the later
// iterations of a step are recorded up front as indirect dispatches, and once the solve has
// converged (or reached max_iterations) this pass sets their workgroup count to zero.
//   STAGE 0 (begin): reset the solve; skip it in a step that stands still (an adaptive frame's
//   surplus steps);
//   STAGE 1: judge the residual of the starting state (after the warm start);
//   STAGE 2: judge the residual after one more iteration;
//   STAGE 3 (end, after the last recorded iteration): count a solve that is still running.
// A finished solve writes its iterations and residual into this step's record.

override STAGE: u32 = 0u;

@group(0) @binding(SLOT_DFSPH_LOG) var<storage, read_write> log: DfsphLog;
// The fluid passes' workgroups, then (at 16 bytes) the walls' own pass's.
@group(0) @binding(SLOT_DFSPH_DISPATCH) var<storage, read_write> dispatch: array<u32, 7>;

fn stand_still() -> bool {
    if (SOLVE == 0u) {
        // Before time_step: the clock has already reached the frame.
        return clock_frame_remaining() <= 0.0;
    }
    return clock_dt() <= 0.0;
}

fn set_dispatch(on: bool) {
    dispatch[0] = select(0u, dfsph.dispatch_x, on);
    dispatch[1] = select(0u, dfsph.dispatch_y, on);
    dispatch[2] = select(0u, 1u, on);
    dispatch[4] = select(0u, dfsph.wall_dispatch_x, on);
    dispatch[5] = select(0u, dfsph.wall_dispatch_y, on);
    dispatch[6] = select(0u, 1u, on);
}

@compute @workgroup_size(1)
fn main() {
    if (STAGE == 0u) {
        let skip = stand_still();
        atomicStore(&log.residual_sum, 0u);
        log.iterations = 0u;
        log.residual = 0.0;
        log.done = select(0u, 1u, skip);
        set_dispatch(!skip);
        return;
    }
    if (log.done != 0u) {
        return;
    }
    if (STAGE == 3u) {
        log.cut_short += 1u;
        log.done = 1u;
        return;
    }
    if (STAGE == 2u) {
        log.iterations += 1u;
    }
    let residual = f32(atomicLoad(&log.residual_sum)) / (dfsph.residual_scale * f32(params.particle_count));
    atomicStore(&log.residual_sum, 0u);
    log.residual = residual;
    var tolerance = dfsph.density_tolerance;
    if (SOLVE == 0u) {
        tolerance = dfsph.divergence_tolerance;
    }
    let converged = residual <= tolerance && log.iterations >= dfsph.min_iterations;
    if (!converged && log.iterations < dfsph.max_iterations) {
        return;
    }
    log.done = 1u;
    set_dispatch(false);
    let slot = min(log.recorded, LOG_CAPACITY - 1u);
    if (SOLVE == 0u) {
        log.records[slot].divergence_iterations = log.iterations;
        log.records[slot].divergence_residual = residual;
        if (!converged) {
            log.not_converged_divergence += 1u;
        }
    } else {
        log.records[slot].density_iterations = log.iterations;
        log.records[slot].density_residual = residual;
        if (!converged) {
            log.not_converged_density += 1u;
        }
        // The density solve ends the step.
        log.recorded += 1u;
    }
}
