// DFSPH walls that mirror the fluid's pressure: no wall neighbours to list for the solves.

fn listed_boundary_gradients(i: u32, x: vec3<f32>) -> BoundaryGradients {
    return boundary_gradients(x);
}
