//! The lattice calibration: the particle mass that makes the initial cubic lattice sit at rest
//! density, and the impulse boundary's pseudo wall strength that does the same at a flat wall,
//! both from sums of the scene's kernel over the lattice in f64.

use crate::scene::Scene;
use crate::sim::smoothing::SmoothingKernel;

/// Sum of the density kernel over an infinite cubic lattice of `spacing`, seen from one lattice
/// site (the site itself included), in f64.
pub fn lattice_kernel_sum(kernel: SmoothingKernel, spacing: f64, h: f64) -> f64 {
    let reach = (h / spacing).ceil() as i64;
    let mut sum = 0.0;
    for k in -reach..=reach {
        for j in -reach..=reach {
            for i in -reach..=reach {
                sum += kernel.w(((i * i + j * j + k * k) as f64) * spacing * spacing, h);
            }
        }
    }
    sum
}

/// Strength of the paper's pseudo wall particle such that the first lattice layer at a flat wall
/// (half a spacing from it) has rest density: the density the missing half-space would have
/// given, over the density of one particle at the wall distance.
pub fn calibrated_wall_density_scale(kernel: SmoothingKernel, spacing: f64, h: f64) -> f64 {
    let reach = (h / spacing).ceil() as i64;
    let w = |r2: f64| kernel.w(r2, h);
    // Sites beyond the wall, seen from a particle half a spacing inside it: offsets i <= -1.
    let mut missing = 0.0;
    for k in -reach..=reach {
        for j in -reach..=reach {
            for i in -reach..=-1 {
                missing += w(((i * i + j * j + k * k) as f64) * spacing * spacing);
            }
        }
    }
    let wall_distance = 0.5 * spacing;
    missing / w(wall_distance * wall_distance)
}

/// Mass per particle such that an interior lattice particle has exactly the rest density.
pub fn lattice_calibrated_mass(scene: &Scene) -> f32 {
    let sum = lattice_kernel_sum(
        scene.kernel,
        scene.spacing as f64,
        scene.kernel_radius as f64,
    );
    (scene.material.rest_density as f64 / sum) as f32
}
