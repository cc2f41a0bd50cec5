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
@group(0) @binding(SLOT_NEIGHBOUR_POSITIONS) var neighbour_positions: texture_2d<f32>;
@group(0) @binding(SLOT_NEIGHBOUR_PRESSURES) var neighbour_pressures: texture_storage_2d<rgba32float, write>;

fn neighbour_position(j: u32) -> vec3<f32> {
    return textureLoad(neighbour_positions, neighbour_texel(j), 0).xyz;
}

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

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let xi = particles[i].position;
    var sum = 0.0;
    if (ALL_PAIRS) {
        for (var j = 0u; j < params.particle_count; j++) {
            let r = separation(xi, neighbour_position(j));
            sum += kernel_w(dot(r, r));
        }
    } else {
        // The neighbours in the walk's order, for the passes after this one (step_neighbours.wgsl).
        var listed = 0u;
        let first = i * STEP_NEIGHBOUR_CAPACITY;
        let home = cell_coord(xi);
        var walk = walk_cells(home);
        while (next_neighbour(&walk)) {
            let j = walk.index;
            let r = separation(xi, neighbour_position(j));
            let r2 = dot(r, r);
            sum += kernel_w(r2);
            if (j != i && r2 < params.h2) {
                if (listed < STEP_NEIGHBOUR_CAPACITY) {
                    neighbour_ids[first + listed] = j;
                }
                listed += 1u;
            }
        }
        neighbour_count[i] = listed;
    }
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
