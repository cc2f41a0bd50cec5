// Composed into integrate without the grid search (all pairs) in place of lib/cell_count.wgsl:
// nothing to count.

fn count_into_cell(i: u32, x: vec3<f32>) {}
