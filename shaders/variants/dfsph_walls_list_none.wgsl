// DFSPH walls that mirror the fluid's pressure: no wall neighbours to list for the solves.

fn list_dfsph_walls(i: u32, x: vec3<f32>) {}
