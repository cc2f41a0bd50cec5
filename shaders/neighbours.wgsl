// Neighbour lookup in the sorted grid, shared by the passes that sum over neighbours (density,
// forces). They bind the sort's outputs at bindings 2 and 3.

@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> cell_count: array<u32>;

// The cells within one kernel radius of a particle's cell: 1 with cells one kernel radius wide
// (27 cells), 2 with half-radius cells (125 smaller cells, ~42% less volume searched).
fn cell_reach() -> i32 {
    return i32(params.cell_reach);
}

// The cells around a particle are (2 reach + 1)^2 contiguous ranges of the sorted buffer: cells
// are numbered x-fastest, so the cells of one row (dy, dz) are adjacent and one range covers them.
struct CellRange {
    start: u32,
    end: u32,
}

// The first and last cell of the row (dy, dz) around `home`, clipped to the grid; `valid` is
// false when the row lies outside it. Shared by every grid the cells index (fluid, boundary).
struct RowCells {
    valid: bool,
    first: u32,
    last: u32,
}

fn row_cells(home: vec3<i32>, dy: i32, dz: i32) -> RowCells {
    let y = home.y + dy;
    let z = home.z + dz;
    let dims = vec3<i32>(params.grid_dims);
    if (y < 0 || y >= dims.y || z < 0 || z >= dims.z) {
        return RowCells(false, 0u, 0u);
    }
    let first = cell_index(vec3<i32>(max(home.x - cell_reach(), 0), y, z));
    let last = cell_index(vec3<i32>(min(home.x + cell_reach(), dims.x - 1), y, z));
    return RowCells(true, first, last);
}

fn row_range(home: vec3<i32>, dy: i32, dz: i32) -> CellRange {
    let row = row_cells(home, dy, dz);
    if (!row.valid) {
        return CellRange(0u, 0u);
    }
    return CellRange(cell_start[row.first], cell_start[row.last] + cell_count[row.last]);
}
