// Composed into integrate without the grid search (all pairs): nothing to count.

fn count_into_cell(i: u32, x: vec3<f32>) {}
