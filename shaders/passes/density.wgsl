#import lib/boundary
#import density_walk
#import step_neighbour_capacity
#import lib/eos
#import lib/neighbour_positions
// Density (paper eq. 4, W_poly6) over the 27 surrounding cells, plus the paper's pseudo wall
// particle (section 3.1.4) when the boundary is the impulse one, or the boundary particles'
// density; then pressure from the selected equation of state (eos.wgsl).

// The paper's ablation: search all particles instead of the grid.
override ALL_PAIRS: bool = false;
// The impulse boundary's pseudo wall particle.
override WALL_DENSITY: bool = true;

@group(0) @binding(SLOT_SORTED) var<storage, read_write> particles: array<Particle>;
@group(0) @binding(SLOT_STEP_NEIGHBOUR_COUNT) var<storage, read_write> neighbour_count: array<u32>;
@group(0) @binding(SLOT_STEP_NEIGHBOURS) var<storage, read_write> neighbour_ids: array<u32>;
@group(0) @binding(SLOT_NEIGHBOUR_PRESSURES) var neighbour_pressures: texture_storage_2d<rgba32float, write>;

// One pseudo wall particle per wall within the kernel radius, weighted by wall_density_scale.
fn wall_density(x: vec3<f32>) -> f32 {
    let to_min = x - params.domain_min;
    let to_max = params.domain_max - x;
    var w = 0.0;
    let periodic = PERIODIC;
    for (var axis = 0u; axis < 3u; axis++) {
        // A periodic axis has no walls.
        if (periodic[axis]) {
            continue;
        }
        w += kernel_w(to_min[axis] * to_min[axis]);
        w += kernel_w(to_max[axis] * to_max[axis]);
    }
    return params.wall_density_scale * params.mass * w;
}

// The candidates a lane has visited: their kernel sum, and the neighbours listed so far.
struct Visited {
    sum: f32,
    listed: u32,
}

// Candidate j of particle i at xi: its kernel term, and a list entry when within the radius
// (`lists` is false for a lane past the last particle, which walks but writes nothing).
fn visit(v: ptr<function, Visited>, i: u32, xi: vec3<f32>, j: u32, lists: bool) {
    let r = separation(xi, neighbour_position(j));
    let r2 = dot(r, r);
    (*v).sum += kernel_w(r2);
    if (j != i && r2 < params.h2) {
        if ((*v).listed < STEP_NEIGHBOUR_CAPACITY && lists) {
            neighbour_ids[i * STEP_NEIGHBOUR_CAPACITY + (*v).listed] = j;
        }
        (*v).listed += 1u;
    }
}

// The shared walk (SHARED_WALK): the rows of cells around the group's cells, from the first
// group member's cell less the reach to the last one's plus the reach. Every lane takes the
// same candidate at once. The extra candidates are beyond every lane's kernel radius and add
// exactly zero, and the rows and their entries come in the per-particle walk's order, so sums
// and lists are bit for bit the per-particle walk's.
fn visit_group_cells(v: ptr<function, Visited>, i: u32, xi: vec3<f32>, first: vec3<i32>, last: vec3<i32>, lists: bool) {
    let dims = vec3<i32>(params.grid_dims);
    let reach = cell_reach();
    for (var dz = -reach; dz <= reach; dz++) {
        for (var dy = -reach; dy <= reach; dy++) {
            let row = row_of(first, dy, dz);
            if (!row.valid) {
                continue;
            }
            let lo = cell_index(vec3<i32>(max(first.x - reach, 0), row.y, row.z));
            let hi = cell_index(vec3<i32>(min(last.x + reach, dims.x - 1), row.y, row.z));
            let end = cell_start[hi] + cell_count[hi];
            for (var j = cell_start[lo]; j < end; j++) {
                visit(v, i, xi, j, lists);
            }
        }
    }
}

// The cells of sorted particles a and b, and whether they lie in one row of cells (one y and
// z), so that every particle between them does too.
struct GroupCells {
    one_row: bool,
    first: vec3<i32>,
    last: vec3<i32>,
}

fn group_cells(a: u32, b: u32) -> GroupCells {
    let first = cell_coord(neighbour_position(a));
    let last = cell_coord(neighbour_position(b));
    return GroupCells(first.y == last.y && first.z == last.z, first, last);
}

// One workgroup is DENSITY_GROUP consecutive sorted particles. With SHARED_WALK (CPU
// adapters, where a workgroup as wide as the SIMD lanes runs as one loop) a group whose
// particles lie in one row of cells walks their cells together, so the lanes never diverge;
// otherwise each lane walks its own particle's cells.
@compute @workgroup_size(DENSITY_GROUP)
fn main(
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(local_invocation_index) lane: u32,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let n = params.particle_count;
    let group_first = (group.x + group.y * groups.x) * DENSITY_GROUP;
    let i = group_first + lane;
    // In the shared walk every lane of a group takes part, past the last particle too.
    if (group_first >= n || (!SHARED_WALK && i >= n)) {
        return;
    }
    let in_range = i < n;
    let group_last = min(group_first + DENSITY_GROUP - 1u, n - 1u);
    let xi = particles[min(i, group_last)].position;
    var v = Visited(0.0, 0u);
    if (ALL_PAIRS) {
        for (var j = 0u; j < n; j++) {
            let r = separation(xi, neighbour_position(j));
            v.sum += kernel_w(dot(r, r));
        }
    } else {
        // The neighbours in the walk's order, for the passes after this one (step_neighbours.wgsl).
        var cells = GroupCells(false, vec3<i32>(0), vec3<i32>(0));
        if (SHARED_WALK && !PERIODIC.x) {
            cells = group_cells(group_first, group_last);
        }
        if (cells.one_row) {
            visit_group_cells(&v, i, xi, cells.first, cells.last, in_range);
        } else {
            var walk = walk_cells(cell_coord(xi));
            while (next_neighbour(&walk)) {
                visit(&v, i, xi, walk.index, in_range);
            }
        }
        if (in_range) {
            neighbour_count[i] = v.listed;
        }
    }
    if (!in_range) {
        return;
    }
    let sum = v.sum;
    var density = params.mass * sum + boundary_density(xi);
    if (WALL_DENSITY) {
        density += wall_density(xi);
    }
    particles[i].density = density;
    var pressure: f32;
    if (EOS != 3u) {
        pressure = pressure_of(density);
        particles[i].pressure = pressure;
    } else {
        pressure = particles[i].pressure;
    }
    textureStore(neighbour_pressures, neighbour_texel(i), vec4<f32>(density, pressure, 0.0, 0.0));
}
