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

/// The factor on the force kernel's gradient that makes the discrete gradient of a linear field
/// exact on an infinite cubic lattice of `spacing`: 3 sum_j W / sum_j |W'(r_j)| r_j (the lattice
/// sum of V_j (x_j - x_i) (x) grad W_ij is then the identity, with V_j = m / rho0 for the
/// calibrated mass).
pub fn lattice_gradient_factor(kernel: SmoothingKernel, spacing: f64, h: f64) -> f64 {
    let reach = (h / spacing).ceil() as i64;
    let mut moment = 0.0;
    for k in -reach..=reach {
        for j in -reach..=reach {
            for i in -reach..=reach {
                let r = (((i * i + j * j + k * k) as f64).sqrt()) * spacing;
                if r > 0.0 && r < h {
                    moment += kernel.gradient(r, h) * r;
                }
            }
        }
    }
    3.0 * lattice_kernel_sum(kernel, spacing, h) / moment
}

/// The scene's factor on the force kernel's gradient: 1 unless `[particles] gradient = "lattice"`.
pub fn gradient_factor(scene: &Scene) -> f64 {
    match scene.gradient {
        crate::scene::GradientNormalisation::Kernel => 1.0,
        crate::scene::GradientNormalisation::Lattice => lattice_gradient_factor(
            scene.kernel,
            scene.spacing as f64,
            scene.kernel_radius as f64,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wendland at two spacings falls 5% short on the lattice, at three nearly not.
    #[test]
    fn the_lattice_gradient_factor_makes_up_the_lattice_sums_shortfall() {
        let w = SmoothingKernel::Wendland;
        assert!((1.0 / lattice_gradient_factor(w, 1.0, 2.0) - 0.9501).abs() < 1e-4);
        assert!((1.0 / lattice_gradient_factor(w, 1.0, 3.0) - 0.9975).abs() < 1e-4);
    }
}
