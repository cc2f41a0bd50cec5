#import step_neighbour_capacity
// The step's neighbour list: density lists each sorted particle's fluid neighbours within the
// kernel radius, in the grid walk's order; the passes after it in the step (forces, DFSPH's
// factor and solves), during which no particle moves, read the list instead of walking 27
// cells again. Sums keep their order, so results are bit for bit the walk's. Composed after
// neighbours.wgsl; STEP_NEIGHBOUR_CAPACITY comes from the composer.

@group(0) @binding(SLOT_STEP_NEIGHBOUR_COUNT) var<storage, read> neighbour_count: array<u32>;
@group(0) @binding(SLOT_STEP_NEIGHBOURS) var<storage, read> neighbour_ids: array<u32>;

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
    let first = i * STEP_NEIGHBOUR_CAPACITY;
    let listed = count <= STEP_NEIGHBOUR_CAPACITY;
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
