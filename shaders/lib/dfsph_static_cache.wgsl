// DFSPH: what dfsph_factor kept of each sorted particle this step, its static boundary
// gradients and its fluid neighbours. No particle moves during the solves, so their iterations
// read these instead of walking the grid and the boundary samples again (composed before
// dfsph_rate.wgsl and dfsph_correct.wgsl).

@group(0) @binding(SLOT_DFSPH_STATIC_GRADIENTS) var<storage, read> static_cache: array<vec4<f32>>;

fn cached_static_gradients(i: u32) -> StaticGradients {
    return StaticGradients(static_cache[2u * i].xyz, static_cache[2u * i + 1u].xyz);
}

@group(0) @binding(SLOT_DFSPH_NEIGHBOUR_COUNT) var<storage, read> neighbour_count: array<u32>;
@group(0) @binding(SLOT_DFSPH_NEIGHBOURS) var<storage, read> neighbour_ids: array<u32>;

// The fluid neighbours of particle i as the grid walk finds them, in its order: from the list,
// or for a particle with more than the list holds, from the walk itself. Used as
//     var walk = step_neighbours(i, home);
//     while (next_step_neighbour(&walk)) { let j = walk.index; ... }
struct StepNeighbours {
    listed: bool,
    next: u32,
    end: u32,
    cells: CellWalk,
    index: u32,
}

fn step_neighbours(i: u32, home: vec3<i32>) -> StepNeighbours {
    let count = neighbour_count[i];
    let first = i * DFSPH_NEIGHBOUR_CAPACITY;
    let listed = count <= DFSPH_NEIGHBOUR_CAPACITY;
    return StepNeighbours(listed, first, first + select(0u, count, listed), walk_cells(home), 0u);
}

fn next_step_neighbour(walk: ptr<function, StepNeighbours>) -> bool {
    if ((*walk).listed) {
        if ((*walk).next >= (*walk).end) {
            return false;
        }
        (*walk).index = neighbour_ids[(*walk).next];
        (*walk).next += 1u;
        return true;
    }
    var cells = (*walk).cells;
    let found = next_neighbour(&cells);
    (*walk).cells = cells;
    (*walk).index = cells.index;
    return found;
}
