// Diagnostic pass: writes the ids of every neighbour (within h, self excluded) of each sorted
// particle, found through the grid exactly as density and forces find them, so tests can compare
// the sets with the naive all-pairs search.

override MAX_NEIGHBOURS: u32 = 128u;

@group(0) @binding(1) var<storage, read> particles: array<Particle>;
@group(0) @binding(4) var<storage, read_write> neighbour_count: array<u32>;
@group(0) @binding(5) var<storage, read_write> neighbour_ids: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= params.particle_count) {
        return;
    }
    let xi = particles[i].position;
    let home = cell_coord(xi);
    var found = 0u;
    for (var dz = -cell_reach(); dz <= cell_reach(); dz++) {
        for (var dy = -cell_reach(); dy <= cell_reach(); dy++) {
            for (var part = 0u; part < ROW_PARTS; part++) {
                let range = row_range(home, dy, dz, part);
                for (var j = range.start; j < range.end; j++) {
                    let r = separation(xi, particles[j].position);
                    if (j != i && dot(r, r) < params.h2) {
                        if (found < MAX_NEIGHBOURS) {
                            neighbour_ids[i * MAX_NEIGHBOURS + found] = particles[j].id;
                        }
                        found += 1u;
                    }
                }
            }
        }
    }
    neighbour_count[i] = found;
}
