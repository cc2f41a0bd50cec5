//! A tank of fluid at rest under gravity, against the analytic hydrostatic state: pressure
//! growing as rho0 g depth, density near rho0 everywhere (no gap at the walls), no motion.

use glam::Vec3;

use crate::scene::Scene;
use crate::sim::params::Particle;

/// What one state of a tank at rest measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticState {
    /// Least-squares slope of pressure against depth over the interior, over rho0 g.
    pub slope_ratio: f64,
    /// Largest |rho / rho0 - 1| over the interior.
    pub interior_density_deviation: f64,
    /// Smallest and largest rho / rho0 of the particles next to a wall (centre within one
    /// spacing of a side wall or the floor), below the surface layers.
    pub wall_layer_density: (f64, f64),
    /// Largest speed, m/s.
    pub max_speed: f64,
    /// Kinetic energy per unit mass, 1/2 mean |v|^2, J/kg.
    pub kinetic_energy: f64,
    /// Fraction of particles within half a spacing of a wall (see `wall_contact_fraction`).
    pub wall_contact_fraction: f64,
    /// Particles in the interior fit and in the wall layer.
    pub interior_count: usize,
    pub wall_layer_count: usize,
    /// The same tank measured over every particle between 15% and 85% of the fill depth, the
    /// wall layers included (`DepthBand`).
    pub band: DepthBand,
}

/// A tank as a user measures it: every particle between 15% and 85% of the fill depth, none
/// left out for being next to a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthBand {
    /// Least-squares slope of pressure against depth over the band, over rho0 g.
    pub slope_ratio: f64,
    /// Largest |rho / median(rho) - 1| over the band.
    pub density_spread: f64,
    /// 99th percentile of the speed over all particles, m/s, and as a fraction of sqrt(g H).
    pub speed_p99: f64,
    pub speed_p99_ratio: f64,
    pub count: usize,
}

impl DepthBand {
    /// `fill_height` is the tank's fill depth H above the floor.
    pub fn measure(scene: &Scene, particles: &[Particle], fill_height: f64) -> Self {
        let rho0 = scene.material.rest_density as f64;
        let g = scene.effects.gravity_vector().length() as f64;
        let floor = floor(scene);
        let band: Vec<&Particle> = particles
            .iter()
            .filter(|p| {
                let depth_fraction = 1.0 - (p.position[1] as f64 - floor) / fill_height;
                (0.15..=0.85).contains(&depth_fraction)
            })
            .collect();
        let points: Vec<(f64, f64)> = band
            .iter()
            .map(|p| (p.position[1] as f64, p.pressure as f64))
            .collect();
        let slope = -least_squares_slope(&points) / (rho0 * g);
        let mut densities: Vec<f64> = band.iter().map(|p| p.density as f64).collect();
        densities.sort_by(f64::total_cmp);
        let median = densities.get(densities.len() / 2).copied().unwrap_or(rho0);
        let density_spread = densities
            .iter()
            .map(|d| (d / median - 1.0).abs())
            .fold(0.0, f64::max);
        let mut speeds: Vec<f64> = particles.iter().map(|p| p.speed() as f64).collect();
        speeds.sort_by(f64::total_cmp);
        let speed_p99 = speeds
            .get(((speeds.len() as f64 * 0.99) as usize).min(speeds.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0.0);
        Self {
            slope_ratio: if band.len() >= 3 { slope } else { f64::NAN },
            density_spread,
            speed_p99,
            speed_p99_ratio: speed_p99 / (g * fill_height).sqrt().max(1e-12),
            count: band.len(),
        }
    }
}

impl std::fmt::Display for DepthBand {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "15-85% depth band: slope {:.4} x rho0 g, density within {:.3}% of its median ({} particles); speed p99 {:.4} m/s = {:.4} sqrt(gH)",
            self.slope_ratio,
            100.0 * self.density_spread,
            self.count,
            self.speed_p99,
            self.speed_p99_ratio
        )
    }
}

/// The slope b of y ~ a + b x by least squares over (x, y) points.
fn least_squares_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for &(x, y) in points {
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    (n * sxy - sx * sy) / (n * sxx - sx * sx)
}

/// The fill depth of a tank scene: the top of its highest fluid block above the floor.
pub fn fill_height(scene: &Scene) -> f64 {
    scene
        .fluids
        .iter()
        .map(|f| f.region.max.y)
        .fold(f32::MIN, f32::max) as f64
        - floor(scene)
}

/// The tank's floor: where the lowest fluid block starts (the domain's floor, or a mesh
/// tank's inside the domain).
pub fn floor(scene: &Scene) -> f64 {
    scene
        .fluids
        .iter()
        .map(|f| f.region.min.y)
        .fold(f32::MAX, f32::min) as f64
}

/// Fraction of particles whose surface (a sphere of half a spacing) is within half a spacing of
/// a wall of the domain box: centre closer than one spacing to a face. The paper's wall
/// sticking shows as many particles pinned there.
pub fn wall_contact_fraction(scene: &Scene, particles: &[Particle]) -> f64 {
    WallContact::measure(scene, particles).any_wall
}

/// Wall contact (centre within one spacing of a face), as fractions of all particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContact {
    pub any_wall: f64,
    pub floor: f64,
    /// The four side walls and the lid: where the paper's particles stuck and stacked.
    pub sides_and_top: f64,
}

impl WallContact {
    pub fn measure(scene: &Scene, particles: &[Particle]) -> Self {
        let s = scene.spacing;
        let n = particles.len().max(1) as f64;
        let (mut any, mut floor, mut sides) = (0, 0, 0);
        for p in particles {
            let x = Vec3::from(p.position);
            let on_floor = x.y - scene.domain.min.y < s;
            let on_side = side_wall_distance(scene, x).min(scene.domain.max.y - x.y) < s;
            any += (on_floor || on_side) as usize;
            floor += on_floor as usize;
            sides += on_side as usize;
        }
        Self {
            any_wall: any as f64 / n,
            floor: floor as f64 / n,
            sides_and_top: sides as f64 / n,
        }
    }
}

/// Distance from `x` to the nearest of the domain box's side walls (x and z faces; a periodic
/// axis has none).
fn side_wall_distance(scene: &Scene, x: Vec3) -> f32 {
    let lo = x - scene.domain.min;
    let hi = scene.domain.max - x;
    [0, 2]
        .into_iter()
        .filter(|&axis| !scene.periodic[axis])
        .map(|axis| lo[axis].min(hi[axis]))
        .fold(f32::INFINITY, f32::min)
}

/// Distance from `x` to the nearest side wall or the floor.
fn wall_distance(scene: &Scene, x: Vec3) -> f32 {
    side_wall_distance(scene, x).min(x.y - scene.domain.min.y)
}

impl HydrostaticState {
    /// Measures a state of a tank whose gravity points down y. The interior leaves out the
    /// particles within one kernel radius of a wall or the floor and within two of the free
    /// surface (the highest particle), where the kernel is cut off.
    pub fn measure(scene: &Scene, particles: &[Particle]) -> Self {
        let rho0 = scene.material.rest_density as f64;
        let g = scene.effects.gravity_vector().length() as f64;
        let h = scene.kernel_radius;
        let s = scene.spacing;
        let top = particles
            .iter()
            .map(|p| p.position[1])
            .fold(f32::MIN, f32::max);
        let below_surface = |x: Vec3| x.y < top - 2.0 * h;
        let interior: Vec<&Particle> = particles
            .iter()
            .filter(|p| {
                let x = Vec3::from(p.position);
                below_surface(x) && wall_distance(scene, x) >= h
            })
            .collect();
        let wall_layer: Vec<&Particle> = particles
            .iter()
            .filter(|p| {
                let x = Vec3::from(p.position);
                below_surface(x) && wall_distance(scene, x) < s
            })
            .collect();

        // p = a + b y by least squares; depth grows as y falls, so the slope is -b.
        let n = interior.len() as f64;
        let points: Vec<(f64, f64)> = interior
            .iter()
            .map(|p| (p.position[1] as f64, p.pressure as f64))
            .collect();
        let b = least_squares_slope(&points);
        let ratio = |p: &&Particle| p.density as f64 / rho0;
        let interior_density_deviation = interior
            .iter()
            .map(|p| (ratio(p) - 1.0).abs())
            .fold(0.0, f64::max);
        let wall_layer_density = wall_layer
            .iter()
            .map(ratio)
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
                (lo.min(r), hi.max(r))
            });
        let max_speed = particles
            .iter()
            .map(|p| p.speed() as f64)
            .fold(0.0, f64::max);
        let kinetic_energy = super::energy::kinetic_energy(particles);
        Self {
            slope_ratio: if n >= 3.0 { -b / (rho0 * g) } else { f64::NAN },
            interior_density_deviation,
            wall_layer_density,
            max_speed,
            kinetic_energy,
            wall_contact_fraction: wall_contact_fraction(scene, particles),
            interior_count: interior.len(),
            wall_layer_count: wall_layer.len(),
            band: DepthBand::measure(scene, particles, fill_height(scene)),
        }
    }
}

impl std::fmt::Display for HydrostaticState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "slope {:.4} x rho0 g ({} interior), interior density dev {:.3}%, wall layer rho/rho0 {:.4}..{:.4} ({}), v_max {:.4} m/s, KE {:.3e} J/kg, wall contact {:.1}%",
            self.slope_ratio,
            self.interior_count,
            100.0 * self.interior_density_deviation,
            self.wall_layer_density.0,
            self.wall_layer_density.1,
            self.wall_layer_count,
            self.max_speed,
            self.kinetic_energy,
            100.0 * self.wall_contact_fraction
        )
    }
}
