//! Energy of a particle state per unit mass: kinetic, potential above the floor, and the
//! equation of state's compression energy. A closed, dissipative system may only lose it.

use crate::scene::{PressureModel, Scene};
use crate::sim::params::Particle;

/// Mean kinetic energy per unit mass, 1/2 mean |v|^2, J/kg.
pub fn kinetic_energy(particles: &[Particle]) -> f64 {
    particles
        .iter()
        .map(|p| 0.5 * (p.speed() as f64).powi(2))
        .sum::<f64>()
        / particles.len().max(1) as f64
}

/// Mean kinetic and potential (above the domain floor, along gravity) energy per unit mass,
/// J/kg.
pub fn kinetic_and_potential(scene: &Scene, particles: &[Particle]) -> (f64, f64) {
    let g = scene.effects.gravity_vector().length() as f64;
    let floor = scene.domain.min.y as f64;
    let n = particles.len().max(1) as f64;
    let ke = kinetic_energy(particles);
    let pe = particles
        .iter()
        .map(|p| g * (p.position[1] as f64 - floor))
        .sum::<f64>()
        / n;
    (ke, pe)
}

/// Mean compression energy per unit mass of p = K((rho/rho0)^gamma - 1) with negative pressure
/// clamped (Yan: gamma 3, K = k; Tait: gamma 7, K = B): the integral of p / rho^2 from rho0,
/// K/rho0 ((x^(gamma-1) - 1)/(gamma - 1) + 1/x - 1) for x = rho/rho0 above 1. The ideal gas
/// p = k (rho - rho0) gives k (ln x + 1/x - 1); DFSPH, incompressible, none.
pub fn internal_energy(scene: &Scene, particles: &[Particle]) -> f64 {
    let rho0 = scene.material.rest_density as f64;
    let k = scene
        .effects
        .pressure
        .stiffness(scene.material.rest_density) as f64;
    let per_particle = |x: f64| match scene.effects.pressure {
        PressureModel::Yan(_) => k / rho0 * ((x * x - 1.0) / 2.0 + 1.0 / x - 1.0),
        PressureModel::Tait(_) => k / rho0 * ((x.powi(6) - 1.0) / 6.0 + 1.0 / x - 1.0),
        PressureModel::IdealGas(_) => k * (x.ln() + 1.0 / x - 1.0),
        // Incompressible: the solver stores no energy in compression.
        PressureModel::Dfsph(_) => 0.0,
    };
    particles
        .iter()
        .map(|p| per_particle((p.density as f64 / rho0).max(1.0)))
        .sum::<f64>()
        / particles.len().max(1) as f64
}

/// Kinetic + potential + compression energy per unit mass, J/kg.
pub fn total_energy(scene: &Scene, particles: &[Particle]) -> f64 {
    let (ke, pe) = kinetic_and_potential(scene, particles);
    ke + pe + internal_energy(scene, particles)
}
