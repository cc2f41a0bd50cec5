#import lib/neighbours
// Diagnostic pass: writes the ids of every neighbour (within h, self excluded) of each sorted
// particle, found through the grid exactly as density and forces find them, so tests can compare
// the sets with the naive all-pairs search.

override MAX_NEIGHBOURS: u32 = 128u;

@group(0) @binding(SLOT_SORTED) var<storage, read> particles: array<Particle>;
@group(0) @binding(SLOT_NEIGHBOUR_COUNT) var<storage, read_write> neighbour_count: array<u32>;
@group(0) @binding(SLOT_NEIGHBOUR_IDS) var<storage, read_write> neighbour_ids: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let xi = particles[i].position;
    let home = cell_coord(xi);
    var found = 0u;
    var walk = walk_cells(home);
    while (next_neighbour(&walk)) {
        let j = walk.index;
        let r = separation(xi, particles[j].position);
        if (j != i && dot(r, r) < params.h2) {
            if (found < MAX_NEIGHBOURS) {
                neighbour_ids[i * MAX_NEIGHBOURS + found] = particles[j].id;
            }
            found += 1u;
        }
    }
    neighbour_count[i] = found;
}
