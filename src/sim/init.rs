//! The initial state: fluid blocks filled on a cubic lattice (its mass: `calibration.rs`).

use glam::Vec3;

use crate::scene::Scene;
use crate::sim::params::Particle;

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
                    if scene.in_obstacle(p, 0.25 * s) {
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
    scene.fluid_particle_count()
}
