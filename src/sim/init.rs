//! The initial state: fluid blocks filled on a cubic lattice, and the particle mass that makes
//! that lattice sit at rest density.

use glam::Vec3;

use crate::scene::Scene;
use crate::sim::params::Particle;
use crate::sim::smoothing::SmoothingKernel;

/// Particles on a cubic lattice of the scene's spacing in every fluid block, ids in order.
/// A block's first layer sits half a spacing inside its face, so blocks at a wall start at the
/// wall margin.
pub fn lattice_particles(scene: &Scene) -> Vec<Particle> {
    let s = scene.spacing;
    let mut particles = Vec::new();
    for block in &scene.fluids {
        let size = block.region.size();
        let counts = [size.x, size.y, size.z].map(|len| ((len / s + 1e-3).floor() as u32).max(1));
        for k in 0..counts[2] {
            for j in 0..counts[1] {
                for i in 0..counts[0] {
                    let p = block.region.min + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * s;
                    if crate::sim::boundary::in_obstacle(scene, p, 0.25 * s) {
                        continue;
                    }
                    let id = particles.len() as u32;
                    particles.push(Particle::new(id, p.into(), block.velocity.into()));
                }
            }
        }
    }
    particles
}

/// Number of particles the scene's blocks hold, without building them (unless obstacles cut
/// into the blocks).
pub fn lattice_particle_count(scene: &Scene) -> u64 {
    if !scene.obstacles.is_empty() {
        return lattice_particles(scene).len() as u64;
    }
    let s = scene.spacing;
    scene
        .fluids
        .iter()
        .map(|block| {
            let size = block.region.size();
            [size.x, size.y, size.z]
                .map(|len| ((len / s + 1e-3).floor() as u64).max(1))
                .iter()
                .product::<u64>()
        })
        .sum()
}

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
