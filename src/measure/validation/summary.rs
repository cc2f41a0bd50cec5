//! A written state in numbers (`wgsph inspect`): density range, speeds and energy, and with its
//! scene the density over rho0, the energy's parts, the tank's depth band and wall contact.

use std::fmt;

use crate::measure::validation::energy::{internal_energy, kinetic_and_potential, kinetic_energy};
use crate::measure::validation::hydrostatic::{fill_height, DepthBand, WallContact};
use crate::scene::Scene;
use crate::sim::params::Particle;

#[derive(Debug, Clone, PartialEq)]
pub struct StateSummary {
    pub particles: usize,
    /// Smallest, largest and mean density, kg/m^3.
    pub density: (f32, f32, f64),
    pub largest_speed: f32,
    /// Mean kinetic energy per unit mass, J/kg.
    pub kinetic: f64,
    pub scene: Option<SceneSummary>,
}

/// What the scene adds to the summary.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSummary {
    pub rest_density: f32,
    /// Per unit mass, J/kg: kinetic, potential, compression.
    pub energy: (f64, f64, f64),
    /// Scenes with gravity: the 15-85% depth band of the tank at rest.
    pub band: Option<DepthBand>,
    pub contact: WallContact,
}

impl StateSummary {
    pub fn measure(particles: &[Particle], scene: Option<&Scene>) -> Self {
        let n = particles.len().max(1) as f64;
        let (lo, hi, sum) = particles
            .iter()
            .fold((f32::MAX, 0.0f32, 0.0f64), |(lo, hi, sum), p| {
                (lo.min(p.density), hi.max(p.density), sum + p.density as f64)
            });
        let lo = if particles.is_empty() { 0.0 } else { lo };
        Self {
            particles: particles.len(),
            density: (lo, hi, sum / n),
            largest_speed: particles.iter().map(|p| p.speed()).fold(0.0, f32::max),
            kinetic: kinetic_energy(particles),
            scene: scene.map(|scene| {
                let (kinetic, potential) = kinetic_and_potential(scene, particles);
                SceneSummary {
                    rest_density: scene.material.rest_density,
                    energy: (kinetic, potential, internal_energy(scene, particles)),
                    band: scene
                        .effects
                        .gravity
                        .is_some()
                        .then(|| DepthBand::measure(scene, particles, fill_height(scene))),
                    contact: WallContact::measure(scene, particles),
                }
            }),
        }
    }
}

impl fmt::Display for StateSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi, mean) = self.density;
        writeln!(f, "particles        {}", self.particles)?;
        writeln!(
            f,
            "density          {lo:.2} .. {hi:.2} kg/m^3, mean {mean:.2}"
        )?;
        writeln!(f, "largest speed    {:.4} m/s", self.largest_speed)?;
        write!(
            f,
            "kinetic energy   {:.4e} J/kg (mean per unit mass)",
            self.kinetic
        )?;
        let Some(s) = &self.scene else {
            return Ok(());
        };
        let rho0 = s.rest_density;
        let (kinetic, potential, compression) = s.energy;
        write!(
            f,
            "\ndensity / rho0   {:.4} .. {:.4}, mean {:.4}",
            lo / rho0,
            hi / rho0,
            mean / rho0 as f64
        )?;
        write!(
            f,
            "\nenergy           {:.5e} J/kg: kinetic {kinetic:.4e}, potential {potential:.5e}, compression {compression:.4e}",
            kinetic + potential + compression
        )?;
        if let Some(band) = &s.band {
            write!(f, "\ntank at rest     {band}")?;
        }
        let c = &s.contact;
        write!(
            f,
            "\nat a wall        {:.2}% of particles within one spacing of a wall face (floor {:.2}%, side walls and lid {:.2}%)",
            100.0 * c.any_wall,
            100.0 * c.floor,
            100.0 * c.sides_and_top
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_holds_the_extremes_and_the_mean() {
        let mut particles: Vec<Particle> = (0..4)
            .map(|i| Particle::new(i, [0.1 * i as f32, 0.0, 0.0], [0.0; 3]))
            .collect();
        for (p, rho) in particles.iter_mut().zip([990.0, 1000.0, 1010.0, 1020.0]) {
            p.density = rho;
        }
        particles[2].velocity = [3.0, 4.0, 0.0];
        let s = StateSummary::measure(&particles, None);
        assert_eq!(s.density, (990.0, 1020.0, 1005.0));
        assert_eq!(s.largest_speed, 5.0);
        assert!((s.kinetic - 0.5 * 25.0 / 4.0).abs() < 1e-9, "{}", s.kinetic);
        assert!(StateSummary::measure(&[], None).density.0 == 0.0);
    }
}
