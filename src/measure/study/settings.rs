//! What a case sweeps: each setting a variant of the base scene, applied one at a time.

use serde::Deserialize;

use crate::scene::{
    AdaptiveTimeStep, BoundaryMethod, BoundarySampling, DfsphParams, DummyBoundary,
    EquationOfStateParams, GradientNormalisation, ImpulseBoundary, ParticleBoundary, PressureForce,
    PressureModel, SamplePressure, Scene, SmoothingKernel, Viscosity, WallPressure,
};

/// A boundary method a study may sweep, each with the settings it starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryChoice {
    Impulse,
    Particles,
    DummyParticles,
}

impl BoundaryChoice {
    pub fn name(self) -> &'static str {
        match self {
            BoundaryChoice::Impulse => "impulse",
            BoundaryChoice::Particles => "particles",
            BoundaryChoice::DummyParticles => "dummy_particles",
        }
    }
}

/// The settings a case may sweep; each value is one run.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Particle spacing, m (the kernel radius keeps its ratio to it).
    #[serde(default)]
    pub spacing: Vec<f32>,
    /// Fixed time step, s (the largest step when the scene's step adapts).
    #[serde(default)]
    pub dt: Vec<f32>,
    /// CFL factor of the adaptive step (turns it on for a fixed-step scene).
    #[serde(default)]
    pub cfl: Vec<f32>,
    /// Speed of sound, m/s (Tait's c; for Yan and the ideal gas, the stiffness giving it).
    #[serde(default)]
    pub speed_of_sound: Vec<f32>,
    /// "impulse", "particles" or "dummy_particles".
    #[serde(default)]
    pub boundary: Vec<BoundaryChoice>,
    /// "harada" or "monaghan".
    #[serde(default)]
    pub pressure_force: Vec<PressureForce>,
    /// Dummy-particle walls' pressure: "conservative" or "extrapolated" (the scene's walls
    /// become dummy particles if they are not).
    #[serde(default)]
    pub wall_pressure: Vec<WallPressure>,
    /// The smoothing kernels: "muller" or "wendland".
    #[serde(default)]
    pub kernel: Vec<SmoothingKernel>,
    /// The force gradient's normalisation: "kernel" or "lattice".
    #[serde(default)]
    pub gradient: Vec<GradientNormalisation>,
    /// The DFSPH solver instead of the scene's equation of state, as [density tolerance,
    /// largest step in s] pairs: the walls (boundary particles) are sampled on the fluid
    /// lattice, artificial viscosity keeps the speed of sound it had.
    #[serde(default)]
    pub dfsph: Vec<[f32; 2]>,
    /// The lift speed, m/s, of every obstacle the base scene lifts (a dam-break gate).
    #[serde(default)]
    pub lift_speed: Vec<f32>,
    /// The artificial viscosity's alpha (the base scene's viscosity must be artificial).
    #[serde(default)]
    pub alpha: Vec<f32>,
}

/// One setting changed from the base scene.
#[derive(Debug, Clone, PartialEq)]
pub enum Setting {
    Base,
    Spacing(f32),
    Dt(f32),
    Cfl(f32),
    SpeedOfSound(f32),
    Boundary(BoundaryChoice),
    PressureForce(PressureForce),
    WallPressure(WallPressure),
    Kernel(SmoothingKernel),
    Gradient(GradientNormalisation),
    Dfsph { tolerance: f32, dt: f32 },
    LiftSpeed(f32),
    Alpha(f32),
}

impl Setting {
    /// The label on the plot and in the table.
    pub fn label(&self) -> String {
        match self {
            Setting::Base => "base".into(),
            Setting::Spacing(v) => format!("spacing {v}"),
            Setting::Dt(v) => format!("dt {v}"),
            Setting::Cfl(v) => format!("cfl {v}"),
            Setting::SpeedOfSound(v) => format!("c {v}"),
            Setting::Boundary(v) => format!("boundary {}", v.name()),
            Setting::PressureForce(v) => format!("force {}", v.name()),
            Setting::WallPressure(v) => format!("walls {}", v.name()),
            Setting::Kernel(v) => format!("kernel {}", v.name()),
            Setting::Gradient(v) => format!("gradient {}", v.name()),
            Setting::Dfsph { tolerance, dt } => format!("dfsph tol {tolerance} dt {dt}"),
            Setting::LiftSpeed(v) => format!("lift {v} m/s"),
            Setting::Alpha(v) => format!("alpha {v}"),
        }
    }

    /// The base scene with this setting; the problem (for the study's error) if it cannot be.
    pub fn apply(&self, base: &Scene) -> std::result::Result<Scene, String> {
        let mut scene = base.clone();
        let rho0 = scene.material.rest_density;
        match self {
            Setting::Base => {}
            Setting::Spacing(s) => apply_spacing(&mut scene, *s),
            Setting::Dt(dt) => scene.dt = *dt,
            Setting::Cfl(cfl) => apply_cfl(&mut scene, *cfl),
            Setting::SpeedOfSound(c) => apply_speed_of_sound(&mut scene, *c, rho0)?,
            Setting::Boundary(method) => apply_boundary(&mut scene, *method)?,
            Setting::PressureForce(force) => apply_pressure_force(&mut scene, *force)?,
            Setting::Gradient(gradient) => scene.gradient = *gradient,
            Setting::Kernel(kernel) => {
                scene.kernel = *kernel;
                if scene.effects.pressure.dfsph().is_some()
                    && scene.kernel != SmoothingKernel::Muller
                {
                    return Err("kernel: DFSPH runs with the paper's kernels".into());
                }
            }
            Setting::WallPressure(pressure) => apply_wall_pressure(&mut scene, *pressure)?,
            Setting::Dfsph { tolerance, dt } => {
                if scene.has_lifted_obstacles() {
                    return Err("dfsph: DFSPH does not lift obstacles".into());
                }
                apply_dfsph(&mut scene, *tolerance, *dt)
            }
            Setting::LiftSpeed(v) => {
                if !scene.has_lifted_obstacles() {
                    return Err("lift_speed: the base scene lifts no obstacle".into());
                }
                if !(v.is_finite() && *v > 0.0) {
                    return Err(format!("lift_speed: must be positive, got {v}"));
                }
                for speed in scene.obstacle_lift_speeds.iter_mut().filter(|s| **s > 0.0) {
                    *speed = *v;
                }
            }
            Setting::Alpha(v) => match &mut scene.effects.viscosity {
                Some(Viscosity::Artificial(artificial)) if v.is_finite() && *v >= 0.0 => {
                    artificial.alpha = *v;
                }
                Some(Viscosity::Artificial(_)) => {
                    return Err(format!("alpha: must be 0 or more, got {v}"));
                }
                _ => return Err("alpha: the base scene's viscosity is not artificial".into()),
            },
        }
        Ok(scene)
    }
}

/// The adaptive step's CFL factor, the step made adaptive with the usual factors if it was not.
fn apply_cfl(scene: &mut Scene, cfl: f32) {
    let adaptive = scene.adaptive.unwrap_or_default();
    scene.adaptive = Some(AdaptiveTimeStep { cfl, ..adaptive });
}

/// A speed of sound, as each equation of state takes it.
fn apply_speed_of_sound(scene: &mut Scene, c: f32, rho0: f32) -> std::result::Result<(), String> {
    match &mut scene.effects.pressure {
        PressureModel::Tait(t) => t.speed_of_sound = c,
        PressureModel::Yan(EquationOfStateParams { stiffness, .. }) => {
            *stiffness = c * c * rho0 / 3.0
        }
        PressureModel::IdealGas(EquationOfStateParams { stiffness, .. }) => *stiffness = c * c,
        PressureModel::Dfsph(_) => {
            return Err("speed_of_sound: DFSPH has no equation of state".into())
        }
    }
    Ok(())
}

/// The pressure force's form.
fn apply_pressure_force(
    scene: &mut Scene,
    force: PressureForce,
) -> std::result::Result<(), String> {
    match &mut scene.effects.pressure {
        PressureModel::Tait(t) => t.force = Some(force),
        PressureModel::Yan(p) | PressureModel::IdealGas(p) => p.force = Some(force),
        PressureModel::Dfsph(_) => {
            return Err("pressure_force: DFSPH's is the symmetric form only".into())
        }
    }
    Ok(())
}

/// Dummy walls with `pressure`.
fn apply_wall_pressure(
    scene: &mut Scene,
    pressure: WallPressure,
) -> std::result::Result<(), String> {
    let walls = match scene.effects.boundary {
        BoundaryMethod::DummyParticles(d) => d,
        _ => Default::default(),
    };
    if scene.effects.pressure.dfsph().is_some() {
        return Err("wall_pressure: DFSPH runs on lattice boundary particles".into());
    }
    scene.effects.boundary = BoundaryMethod::DummyParticles(DummyBoundary { pressure, ..walls });
    Ok(())
}

/// A new spacing with the kernel radius's ratio to it kept.
fn apply_spacing(scene: &mut Scene, s: f32) {
    let ratio = scene.kernel_radius / scene.spacing;
    scene.spacing = s;
    scene.kernel_radius = ratio * s;
    // A periodic axis (a plane flow's width) becomes the least whole number of
    // spacings that holds three kernel radii, if it is now too narrow or not a
    // whole number of spacings; fluid blocks that spanned it span it still.
    for axis in (0..3).filter(|&a| scene.periodic[a]) {
        let (min, max) = (scene.domain.min[axis], scene.domain.max[axis]);
        let layers = (max - min) / s;
        let whole = (layers - layers.round()).abs() <= 1e-3;
        let least = (3.0 * scene.kernel_radius / s - 1e-3).ceil();
        if whole && layers.round() >= least {
            continue;
        }
        let width = least.max(layers.round()) * s;
        for fluid in &mut scene.fluids {
            if (fluid.region.min[axis] - min).abs() < 1e-6
                && (fluid.region.max[axis] - max).abs() < 1e-6
            {
                fluid.region.max[axis] = min + width;
            }
        }
        scene.domain.max[axis] = min + width;
    }
}

fn apply_boundary(scene: &mut Scene, method: BoundaryChoice) -> std::result::Result<(), String> {
    scene.effects.boundary = match method {
        BoundaryChoice::Impulse => BoundaryMethod::Impulse(ImpulseBoundary {
            restitution: 0.3,
            wall_density_scale: None,
        }),
        BoundaryChoice::Particles => BoundaryMethod::Particles(ParticleBoundary {
            friction: 0.0,
            volume_scale: None,
            sampling: Default::default(),
            pressure: Default::default(),
        }),
        BoundaryChoice::DummyParticles => BoundaryMethod::DummyParticles(Default::default()),
    };
    if !scene.obstacles.is_empty() && method == BoundaryChoice::Impulse {
        return Err("obstacles need boundary particles".into());
    }
    Ok(())
}

/// DFSPH at `tolerance` with a largest step `dt`, on lattice boundary particles and the paper's
/// kernels.
fn apply_dfsph(scene: &mut Scene, tolerance: f32, dt: f32) {
    let rho0 = scene.material.rest_density;
    let c = scene.effects.pressure.speed_of_sound(rho0);
    if let Some(Viscosity::Artificial(a)) = &mut scene.effects.viscosity {
        a.speed_of_sound = a.speed_of_sound.or((c > 0.0).then_some(c));
    }
    scene.effects.pressure = PressureModel::Dfsph(DfsphParams {
        density_tolerance: tolerance,
        ..Default::default()
    });
    // DFSPH solves against lattice samples holding a pressure of their own, as the shipped DFSPH
    // scenes do, with the base scene's kernel and gradient normalisation (a uniform scale on the
    // force gradient leaves the solves' velocity correction as it is and scales the pressure
    // that makes it).
    match &mut scene.effects.boundary {
        BoundaryMethod::Particles(p) => {
            p.sampling = BoundarySampling::Lattice;
            p.pressure = SamplePressure::Solved;
        }
        BoundaryMethod::DummyParticles(_) => {
            scene.effects.boundary = BoundaryMethod::Particles(ParticleBoundary {
                friction: 0.0,
                volume_scale: None,
                sampling: BoundarySampling::Lattice,
                pressure: SamplePressure::Solved,
            })
        }
        BoundaryMethod::Impulse(_) => {}
    }
    scene.dt = dt;
}

impl Sweep {
    /// The base, then every value of every setting.
    pub fn settings(&self) -> Vec<Setting> {
        let mut out = vec![Setting::Base];
        out.extend(self.spacing.iter().map(|&v| Setting::Spacing(v)));
        out.extend(self.dt.iter().map(|&v| Setting::Dt(v)));
        out.extend(self.cfl.iter().map(|&v| Setting::Cfl(v)));
        out.extend(
            self.speed_of_sound
                .iter()
                .map(|&v| Setting::SpeedOfSound(v)),
        );
        out.extend(self.boundary.iter().copied().map(Setting::Boundary));
        out.extend(
            self.pressure_force
                .iter()
                .copied()
                .map(Setting::PressureForce),
        );
        out.extend(
            self.wall_pressure
                .iter()
                .copied()
                .map(Setting::WallPressure),
        );
        out.extend(self.kernel.iter().copied().map(Setting::Kernel));
        out.extend(self.gradient.iter().copied().map(Setting::Gradient));
        out.extend(
            self.dfsph
                .iter()
                .map(|&[tolerance, dt]| Setting::Dfsph { tolerance, dt }),
        );
        out.extend(self.lift_speed.iter().map(|&v| Setting::LiftSpeed(v)));
        out.extend(self.alpha.iter().map(|&v| Setting::Alpha(v)));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::{BoundaryChoice, Setting, Sweep};
    use crate::scene::{PressureForce, WallPressure};

    #[test]
    fn a_sweep_reads_its_choices_as_the_scene_does_and_names_the_valid_ones() {
        let sweep: Sweep = toml::from_str(
            "boundary = [\"dummy_particles\"]\npressure_force = [\"monaghan\"]\nwall_pressure = [\"extrapolated\"]\n",
        )
        .unwrap();
        assert_eq!(
            sweep.settings(),
            [
                Setting::Base,
                Setting::Boundary(BoundaryChoice::DummyParticles),
                Setting::PressureForce(PressureForce::Monaghan),
                Setting::WallPressure(WallPressure::Extrapolated),
            ]
        );
        assert_eq!(sweep.settings()[3].label(), "walls extrapolated");
        let refused = toml::from_str::<Sweep>("wall_pressure = [\"extrapolate\"]")
            .unwrap_err()
            .to_string();
        assert!(
            refused.contains("conservative") && refused.contains("extrapolated"),
            "{refused}"
        );
    }

    #[test]
    fn an_alpha_sets_the_artificial_viscosity_and_needs_one() {
        use crate::scene::{Scene, Viscosity};
        let sweep: Sweep = toml::from_str("alpha = [0.01]").unwrap();
        assert_eq!(sweep.settings(), [Setting::Base, Setting::Alpha(0.01)]);
        let text = include_str!("../../../scenes/wavemaker_t09.toml");
        let flume =
            Scene::from_toml(text, std::path::Path::new("scenes/wavemaker_t09.toml")).unwrap();
        let lower = Setting::Alpha(0.01).apply(&flume).unwrap();
        assert!(matches!(
            lower.effects.viscosity,
            Some(Viscosity::Artificial(a)) if a.alpha == 0.01
        ));
        assert!(Setting::Alpha(-1.0).apply(&flume).is_err());
        let inviscid = text.replace("[viscosity]\nmethod = \"artificial\"\nalpha = 0.02\n", "");
        assert_ne!(inviscid, text, "the flume's viscosity moved");
        let inviscid =
            Scene::from_toml(&inviscid, std::path::Path::new("scenes/wavemaker_t09.toml")).unwrap();
        let refused = Setting::Alpha(0.01).apply(&inviscid).unwrap_err();
        assert!(refused.contains("not artificial"), "{refused}");
    }
}
