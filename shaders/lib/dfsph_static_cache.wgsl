#import lib/dfsph_common
#import lib/step_neighbours
#import lib/neighbour_positions
// DFSPH: the static boundary gradients dfsph_factor kept for each sorted particle this step.
// No particle moves during the solves, so their iterations read these instead of walking the
// boundary samples again (composed before dfsph_rate.wgsl and dfsph_correct.wgsl).

@group(0) @binding(SLOT_DFSPH_STATIC_GRADIENTS) var<storage, read> static_cache: array<vec4<f32>>;

fn cached_static_gradients(i: u32) -> StaticGradients {
    return StaticGradients(static_cache[2u * i].xyz, static_cache[2u * i + 1u].xyz);
}
