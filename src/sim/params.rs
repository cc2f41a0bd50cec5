//! `#[repr(C)]` Pod mirrors of the WGSL structs in shaders/lib/common.wgsl (checked field by field in tests/shaders.rs).

use bytemuck::{Pod, Zeroable};

use crate::scene::{BoundaryMethod, Effects, PressureModel, Scene, Viscosity};

/// One particle, 48 bytes, laid out as WGSL's `Particle`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Particle {
    pub position: [f32; 3],
    /// Stable identity: the particle's index in the initial state, carried through every sort.
    pub id: u32,
    pub velocity: [f32; 3],
    pub density: f32,
    pub pressure: f32,
    /// DFSPH: the summed kappa each solve applied in the last step (warm start); zero otherwise.
    pub kappa_density: f32,
    pub kappa_divergence: f32,
    /// `Particle::REMOVED` once the particle has left a domain without walls.
    pub flags: u32,
}

impl Particle {
    pub fn new(id: u32, position: [f32; 3], velocity: [f32; 3]) -> Self {
        Self {
            position,
            id,
            velocity,
            density: 0.0,
            pressure: 0.0,
            kappa_density: 0.0,
            kappa_divergence: 0.0,
            flags: 0,
        }
    }

    /// The flag of a particle that left a domain without walls: parked far outside it, in no
    /// neighbour's reach, and left out of every output (WGSL `PARTICLE_REMOVED`).
    pub const REMOVED: u32 = 1;

    pub fn is_removed(&self) -> bool {
        self.flags & Self::REMOVED != 0
    }

    pub fn speed(&self) -> f32 {
        glam::Vec3::from(self.velocity).length()
    }
}

/// The uniform grid the counting sort bins particles into: cells one kernel radius wide (the
/// paper's), or `cells_per_kernel_radius` = 2 for half-radius cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    pub dims: [u32; 3],
    pub cells_per_kernel_radius: u32,
}

impl Grid {
    /// The default grid (`CellSize::default()`).
    pub fn for_scene(scene: &Scene) -> Self {
        Self::with_cells(
            scene,
            crate::sim::CellSize::default().cells_per_kernel_radius(),
        )
    }

    /// `cells_per_kernel_radius` cells across each kernel radius.
    pub fn with_cells(scene: &Scene, cells_per_kernel_radius: u32) -> Self {
        let cell = Self::cell_size_of(scene, cells_per_kernel_radius);
        let size = scene.domain.size() / cell;
        // Along a periodic axis the cells must tile the length exactly once (the last cell
        // takes the remainder), so a neighbour across the seam is in the wrapped-around cell.
        let mut dims = [0u32; 3];
        for axis in 0..3 {
            let cells = if scene.periodic[axis] {
                (size[axis] + 1e-4).floor()
            } else {
                size[axis].ceil()
            };
            dims[axis] = (cells as u32).max(1);
        }
        Self {
            dims,
            cells_per_kernel_radius,
        }
    }

    fn cell_size_of(scene: &Scene, cells_per_kernel_radius: u32) -> f32 {
        scene.kernel_radius / cells_per_kernel_radius.max(1) as f32
    }

    /// The cell width, as the shaders get it.
    pub fn cell_size(&self, scene: &Scene) -> f32 {
        Self::cell_size_of(scene, self.cells_per_kernel_radius)
    }

    pub fn cell_count(&self) -> u64 {
        self.dims.iter().map(|&d| d as u64).product()
    }
}

/// Simulation constants, laid out as WGSL's `SimParams` (176 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SimParams {
    pub domain_min: [f32; 3],
    pub particle_count: u32,
    pub domain_max: [f32; 3],
    pub cell_size: f32,
    pub grid_dims: [u32; 3],
    pub cell_count: u32,
    pub gravity: [f32; 3],
    pub dt: f32,
    pub h: f32,
    pub h2: f32,
    pub mass: f32,
    pub rest_density: f32,
    pub stiffness: f32,
    /// mu (Müller), epsilon (XSPH) or alpha (artificial); unused without viscosity.
    pub viscosity_strength: f32,
    pub restitution: f32,
    pub wall_density_scale: f32,
    /// The density kernel's and the force gradient's normalisations (`SmoothingKernel`).
    pub density_kernel_coef: f32,
    pub gradient_kernel_coef: f32,
    pub visc_laplacian_coef: f32,
    pub wall_margin: f32,
    pub clamp_negative_pressure: u32,
    /// c of the artificial viscosity.
    pub speed_of_sound: f32,
    /// Friction (viscosity coefficient) between fluid and boundary particles.
    pub boundary_friction: f32,
    /// The pressure model's speed of sound, for the CFL condition.
    pub eos_speed_of_sound: f32,
    /// Adaptive time step: CFL factor, force factor, the viscous limit h^2 nu^-1 times its
    /// factor (or f32::MAX), and the smallest step.
    pub cfl: f32,
    pub force_factor: f32,
    pub viscous_dt_limit: f32,
    pub min_dt: f32,
    /// gamma of the surface tension (0 without).
    pub surface_tension: f32,
    /// Velocity decay rate of the `[damping]` settling phase, 1/s (0 outside it).
    pub damping_rate: f32,
    /// Grid cells per kernel radius (1 or 2): how many cells out the neighbour search reaches.
    pub cell_reach: u32,
    /// `[gradient_correction]`: below this determinant a particle keeps the plain gradient (0
    /// without the correction).
    pub correction_min_determinant: f32,
    /// The domain's length along each periodic axis (0 along the others).
    pub period: [f32; 3],
    /// Dummy-particle walls: the distance below which a fluid particle and a wall particle
    /// repel each other on contact (0 for other boundaries).
    pub contact_radius: f32,
    /// Dummy-particle walls: how far from a wall face its contact reaches, m (0 for other
    /// boundaries), and the contact's stiffness k, m^2/s^2: the potential k/2 (1 - d/d0)^2.
    pub face_contact_range: f32,
    pub face_contact_stiffness: f32,
    pub _pad_end: [f32; 2],
}

/// One dummy wall particle's state, extrapolated from the fluid each step (wall_pressure.wgsl),
/// laid out as WGSL's `WallState`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct WallState {
    /// The velocity the viscosity sees (no slip: minus the fluid's interpolated velocity).
    pub velocity: [f32; 3],
    pub pressure: f32,
    pub density: f32,
    /// The fluid's share of the density a resting lattice filling the domain gives the wall
    /// particle (static): what its fluid neighbours' density is measured against.
    pub rest_fluid_density: f32,
    pub _pad: [f32; 2],
}

/// Which variant of each pass a scene's effects need: the values of the pipeline-overridable
/// constants, so an absent effect is compiled out rather than branched over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Specialisation {
    /// `EOS` in density.wgsl: 0 Yan, 1 ideal gas, 2 Tait, 3 none (DFSPH).
    pub eos: u32,
    /// `VISCOSITY` in forces.wgsl: 0 none, 1 Müller, 2 XSPH, 3 artificial.
    pub viscosity: u32,
    /// `PRESSURE_FORM` in forces.wgsl: 0 Harada (the paper's), 1 Monaghan's symmetric form, 2
    /// none (DFSPH).
    pub pressure_form: u32,
    /// `GRAVITY` in integrate.wgsl.
    pub gravity: bool,
    /// `WALL_DENSITY` in density.wgsl: the impulse boundary's pseudo wall particle.
    pub wall_density: bool,
    /// Boundary particles: density and forces are composed with boundary_particles.wgsl.
    pub boundary_particles: bool,
    /// Dummy-particle walls: the wall_pressure pass, and forces read each wall particle's
    /// extrapolated state (boundary_wall_state.wgsl).
    pub wall_pressure: bool,
    /// Dummy-particle walls without slip: the viscosity acts against the wall velocity.
    pub no_slip: bool,
    /// Dummy-particle walls with `pressure = "conservative"` (else Adami's extrapolation).
    pub conservative_walls: bool,
    /// Axes along which the domain wraps around: the neighbour search crosses the seam and
    /// integrate wraps positions.
    pub periodic: [bool; 3],
    /// `KERNEL` in kernels.wgsl: the smoothing kernel of the neighbour passes.
    pub kernel: crate::sim::smoothing::SmoothingKernel,
    /// `ADAPTIVE` in integrate.wgsl: the step size comes from the GPU clock.
    pub adaptive: bool,
    /// Surface tension: forces is composed with surface_tension.wgsl after surface_normals.
    pub surface_tension: bool,
    /// `DAMPING` in integrate.wgsl: the settling phase's velocity decay.
    pub damping: bool,
    /// DFSPH: the pressure comes from its solves (`EOS` 3, `PRESSURE_FORM` 2, the dfsph_*
    /// passes, `VELOCITY_ADVANCED` in integrate.wgsl).
    pub dfsph: bool,
    /// DFSPH with its divergence-free solve.
    pub divergence_solve: bool,
    /// DFSPH on lattice boundary particles that hold their own pressure (the dfsph_walls pass,
    /// and dfsph_correct composed with dfsph_walls_push.wgsl).
    pub dfsph_walls: bool,
    /// `[gradient_correction]`: 0 none; 1 `particle`, 2 `symmetric` (the gradient_correction
    /// pass after density, and forces and the DFSPH passes composed with
    /// gradient_correction_binding.wgsl).
    pub gradient_correction: u32,
    /// Obstacles: integrate is composed with their guard (obstacles_guard.wgsl).
    pub obstacles: bool,
    /// The registered effects the scene names (`sim::registry`): each composes its integrate
    /// hook.
    pub effects: EffectSet,
    /// `DOMAIN_WALLS`: the domain's faces are walls (their face contact); false, only the
    /// grid's extent, its clamp a counted guard.
    pub domain_walls: bool,
    /// Lifted obstacles: the boundary's walks leave out the samples a lifted obstacle has risen
    /// off (boundary_lift.wgsl), and the guard and contact follow the risen boxes.
    pub lifted_obstacles: bool,
    /// Moving solids: the boundary's walks also look up each moving group in its rest frame
    /// and move its samples (boundary_motion.wgsl).
    pub moving_solids: bool,
}

impl Specialisation {
    pub fn for_effects(effects: &Effects) -> Self {
        Self {
            eos: match effects.pressure {
                PressureModel::Yan(_) => 0,
                PressureModel::IdealGas(_) => 1,
                PressureModel::Tait(_) => 2,
                PressureModel::Dfsph(_) => 3,
            },
            viscosity: match effects.viscosity {
                None => 0,
                Some(Viscosity::Muller(_)) => 1,
                Some(Viscosity::Xsph(_)) => 2,
                Some(Viscosity::Artificial(_)) => 3,
            },
            pressure_form: match (effects.pressure, effects.pressure.force()) {
                (PressureModel::Dfsph(_), _) => 2,
                (_, crate::scene::PressureForce::Harada) => 0,
                (_, crate::scene::PressureForce::Monaghan) => 1,
            },
            gravity: effects.gravity.is_some(),
            wall_density: matches!(effects.boundary, BoundaryMethod::Impulse(_)),
            boundary_particles: effects.boundary.has_particles(),
            wall_pressure: matches!(effects.boundary, BoundaryMethod::DummyParticles(_)),
            no_slip: matches!(
                effects.boundary,
                BoundaryMethod::DummyParticles(crate::scene::DummyBoundary {
                    slip: crate::scene::Slip::No,
                    ..
                })
            ) && effects.viscosity.is_some(),
            conservative_walls: matches!(
                effects.boundary,
                BoundaryMethod::DummyParticles(crate::scene::DummyBoundary {
                    pressure: crate::scene::WallPressure::Conservative,
                    ..
                })
            ),
            periodic: [false; 3],
            kernel: Default::default(),
            adaptive: false,
            surface_tension: effects.surface_tension.is_some(),
            damping: effects.damping.is_some(),
            dfsph: effects.pressure.dfsph().is_some(),
            divergence_solve: effects.pressure.dfsph().is_some_and(|d| d.divergence_solve),
            dfsph_walls: effects.dfsph_solved_walls(),
            gradient_correction: match effects.gradient_correction {
                None => 0,
                Some(crate::scene::GradientCorrection::Particle(_)) => 1,
                Some(crate::scene::GradientCorrection::Symmetric(_)) => 2,
            },
            // Scene-level settings, filled in by the plan.
            obstacles: false,
            lifted_obstacles: false,
            moving_solids: false,
            effects: Default::default(),
            domain_walls: true,
        }
    }
}

/// The GPU clock of an adaptive run, laid out as WGSL's `Clock`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Clock {
    pub time: f32,
    pub dt: f32,
    pub frame_end: f32,
    pub steps: u32,
    /// Smallest and largest step since the frame began.
    pub dt_min: f32,
    pub dt_max: f32,
    pub _pad: [u32; 2],
}

impl SimParams {
    pub fn new(scene: &Scene, grid: Grid, particle_count: u32, mass: f32) -> Self {
        let h = scene.kernel_radius as f64;
        let effects = &scene.effects;
        // The impulse boundary's response; with boundary particles the same clamp is only a
        // guard that stops (restitution 0) a particle that got through.
        let (restitution, wall_density_scale, boundary_friction) = match effects.boundary {
            BoundaryMethod::Impulse(b) => (
                b.restitution,
                b.wall_density_scale.unwrap_or_else(|| {
                    crate::sim::calibration::calibrated_wall_density_scale(
                        scene.kernel,
                        scene.spacing as f64,
                        h,
                    ) as f32
                }),
                0.0,
            ),
            BoundaryMethod::Particles(b) => (0.0, 0.0, b.friction),
            BoundaryMethod::DummyParticles(_) => (0.0, 0.0, 0.0),
        };
        let speed_of_sound = match effects.viscosity {
            Some(Viscosity::Artificial(a)) => a.speed_of_sound,
            _ => None,
        }
        .unwrap_or_else(|| effects.pressure.speed_of_sound(scene.material.rest_density));
        Self {
            domain_min: scene.domain.min.into(),
            particle_count,
            domain_max: scene.domain.max.into(),
            cell_size: grid.cell_size(scene),
            grid_dims: grid.dims,
            cell_count: grid.cell_count() as u32,
            gravity: effects.gravity_vector().into(),
            dt: scene.dt,
            h: scene.kernel_radius,
            h2: scene.kernel_radius * scene.kernel_radius,
            mass,
            rest_density: scene.material.rest_density,
            stiffness: effects.pressure.stiffness(scene.material.rest_density),
            viscosity_strength: effects.viscosity.map(|v| v.strength()).unwrap_or(0.0),
            restitution,
            wall_density_scale,
            density_kernel_coef: scene.kernel.density_coef(h) as f32,
            gradient_kernel_coef: (scene.kernel.gradient_coef(h)
                * crate::sim::calibration::gradient_factor(scene))
                as f32,
            visc_laplacian_coef: crate::sim::smoothing::visc_laplacian_coef(h) as f32,
            wall_margin: wall_margin(scene),
            clamp_negative_pressure: effects.pressure.clamp_negative() as u32,
            speed_of_sound,
            boundary_friction,
            eos_speed_of_sound: effects.pressure.speed_of_sound(scene.material.rest_density),
            cfl: scene.adaptive.map(|a| a.cfl).unwrap_or(0.0),
            force_factor: scene.adaptive.map(|a| a.force_factor).unwrap_or(0.0),
            viscous_dt_limit: match (scene.adaptive, effects.viscosity) {
                (Some(a), Some(Viscosity::Muller(m))) if m.mu > 0.0 => {
                    let nu = m.mu / scene.material.rest_density;
                    a.viscous_factor * scene.kernel_radius * scene.kernel_radius / nu
                }
                _ => f32::MAX,
            },
            min_dt: scene.adaptive.map(|a| a.min_dt).unwrap_or(scene.dt),
            surface_tension: effects.surface_tension.map(|t| t.gamma()).unwrap_or(0.0),
            damping_rate: match effects.damping {
                Some(d) if d.until > 0.0 => d.rate,
                _ => 0.0,
            },
            cell_reach: grid.cells_per_kernel_radius,
            correction_min_determinant: effects
                .gradient_correction
                .map(|c| c.min_determinant())
                .unwrap_or(0.0),
            period: std::array::from_fn(|axis| {
                if scene.periodic[axis] {
                    scene.domain.size()[axis]
                } else {
                    0.0
                }
            }),
            contact_radius: match effects.boundary {
                BoundaryMethod::DummyParticles(_) => CONTACT_RADIUS * scene.spacing,
                _ => 0.0,
            },
            face_contact_range: match effects.boundary {
                BoundaryMethod::DummyParticles(_) => FACE_CONTACT_RANGE * scene.spacing,
                _ => 0.0,
            },
            face_contact_stiffness: match effects.boundary {
                BoundaryMethod::DummyParticles(d) => (d.face_contact_speed
                    * effects.pressure.speed_of_sound(scene.material.rest_density))
                .powi(2),
                _ => 0.0,
            },
            _pad_end: [0.0; 2],
        }
    }
}

/// The contact radius of dummy-particle walls, in particle spacings: closer than a resting
/// lattice ever comes (a spacing, a little less under the weight of a deep tank), so the
/// contact force acts only on a particle driven into the wall.
pub const CONTACT_RADIUS: f32 = 0.9;

/// The reach of dummy walls' face contact, in particle spacings: short of the half spacing a
/// resting lattice keeps from a face, so the lattice never feels it.
pub const FACE_CONTACT_RANGE: f32 = 0.4;

/// Conservative dummy walls: a wall particle whose rest fluid density is below this fraction of
/// the largest any wall particle has (the first layer of a flat wall), deep in the wall or in a
/// corner and barely in reach of any fluid site, stores no energy and never pushes, since
/// measuring its neighbours against so small a share would turn a slight approach into an
/// enormous pressure. Its rest fluid density is stored as zero.
pub const MIN_REST_FLUID_SHARE: f64 = 0.3;

/// Where integrate's box clamp holds particles: half a spacing inside each wall for the
/// impulse boundary (a rendered sphere touches the wall, a lattice block filled from the wall
/// starts at rest) and the Akinci or mirrored lattice samples; at the wall faces for walls with
/// their own pressure (dummy particles, DFSPH's solved samples), which keeps the fluid about half
/// a spacing off, so the clamp acts only on a particle that broke through.
pub fn wall_margin(scene: &Scene) -> f32 {
    match scene.effects.boundary {
        BoundaryMethod::DummyParticles(_) => 0.0,
        _ if scene.effects.dfsph_solved_walls() => 0.0,
        _ => 0.5 * scene.spacing,
    }
}

/// Which registered effects a scene names: one bit each, by the effect's place in
/// `registry::REGISTERED`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct EffectSet(pub u32);

impl EffectSet {
    pub fn contains(self, index: usize) -> bool {
        self.0 & (1 << index) != 0
    }

    /// The set with the effect at `index` in it too.
    pub fn with(self, index: usize) -> Self {
        Self(self.0 | 1 << index)
    }
}
