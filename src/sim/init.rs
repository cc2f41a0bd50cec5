//! The initial state: fluid blocks filled on a cubic lattice (its mass: `calibration.rs`).

use crate::scene::Scene;
use crate::sim::params::Particle;

/// Particles on the scene's fluid lattice sites (`Scene::fluid_sites`), ids in order.
pub fn lattice_particles(scene: &Scene) -> Vec<Particle> {
    scene
        .fluid_sites()
        .enumerate()
        .map(|(id, (p, block))| Particle::new(id as u32, p.into(), block.velocity.into()))
        .collect()
}
