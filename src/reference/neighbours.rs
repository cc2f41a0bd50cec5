//! The naive all-pairs neighbour search: the oracle for the grid search.

use glam::DVec3;

/// For each position, the indices of all other positions closer than `h` (f64, every pair).
pub fn all_pairs(positions: &[DVec3], h: f64) -> Vec<Vec<usize>> {
    positions
        .iter()
        .enumerate()
        .map(|(i, &xi)| {
            positions
                .iter()
                .enumerate()
                .filter(|&(j, &xj)| j != i && (xi - xj).length_squared() < h * h)
                .map(|(j, _)| j)
                .collect()
        })
        .collect()
}
