#import lib/dfsph_common
// DFSPH: each thread's residual into the running solve's fixed-point sum (a workgroup sum, then
// one atomic add), shared by dfsph_source and dfsph_walls (both declare `log`). Call it from
// uniform control flow: it holds workgroup barriers.

var<workgroup> residual_partial: array<f32, WORKGROUP_SIZE>;

fn add_residual(lane: u32, residual: f32) {
    // A runaway thread counts as 100% so the fixed-point sum stays in range.
    residual_partial[lane] = select(1.0, min(residual, 1.0), residual == residual);
    workgroupBarrier();
    for (var stride = WORKGROUP_SIZE / 2u; stride > 0u; stride = stride / 2u) {
        if (lane < stride) {
            residual_partial[lane] += residual_partial[lane + stride];
        }
        workgroupBarrier();
    }
    if (lane == 0u) {
        atomicAdd(&log.residual_sum, u32(round(residual_partial[0] * dfsph.residual_scale)));
    }
}
