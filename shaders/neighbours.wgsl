// Neighbour lookup in the sorted grid, shared by the passes that sum over neighbours (density,
// forces). They bind the sort's outputs at bindings 2 and 3.

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> cell_count: array<u32>;

// The 27 cells around a particle are 9 contiguous ranges of the sorted buffer: cells are numbered
// x-fastest, so the (up to) three cells of one row (dy, dz) are adjacent and one range covers them.
struct CellRange {
    start: u32,
    end: u32,
}

fn row_range(home: vec3<i32>, dy: i32, dz: i32) -> CellRange {
    let y = home.y + dy;
    let z = home.z + dz;
    let dims = vec3<i32>(params.grid_dims);
    if (y < 0 || y >= dims.y || z < 0 || z >= dims.z) {
        return CellRange(0u, 0u);
    }
    let x0 = max(home.x - 1, 0);
    let x1 = min(home.x + 1, dims.x - 1);
    let first = cell_index(vec3<i32>(x0, y, z));
    let last = cell_index(vec3<i32>(x1, y, z));
    return CellRange(cell_start[first], cell_start[last] + cell_count[last]);
}
