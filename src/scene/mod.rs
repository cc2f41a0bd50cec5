//! Scene files: the TOML schema, its validation and the derived quantities a run needs.
//!
//! Parsing is strict: unknown keys are errors (the TOML parser names key, line and column), and
//! every value is checked with a message that names the file, the key and what would be valid.

pub mod effects;
#[cfg(test)]
mod rejections;

use std::path::{Path, PathBuf};

use glam::Vec3;
use serde::Deserialize;

use crate::error::{Error, Result};
pub use effects::{
    AkinciSurfaceTension, ArtificialViscosity, BoundaryMethod, BoundarySampling, Damping,
    DfsphParams, DummyBoundary, Effects, EquationOfStateParams, GradientCorrection,
    GradientCorrectionParams, Gravity, ImpulseBoundary, MullerViscosity, ParticleBoundary,
    PressureForce, PressureModel, Slip, SmoothingKernel, SurfaceTension, TaitParams, Viscosity,
    WallPressure, XsphViscosity,
};

/// The bundled default scene, so `wgsph run` works from any folder.

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: Option<String>,
    domain: RawDomain,
    particles: RawParticles,
    #[serde(rename = "fluid")]
    fluids: Vec<RawFluid>,
    /// Static boxes inside the domain (need a boundary made of particles).
    #[serde(rename = "obstacle", default)]
    obstacles: Vec<RawBox>,
    material: RawMaterial,
    // Effect tables are typed in a second step, so errors can name the method.
    pressure: Option<toml::Value>,
    viscosity: Option<toml::Value>,
    surface_tension: Option<toml::Value>,
    gravity: Option<toml::Value>,
    damping: Option<toml::Value>,
    gradient_correction: Option<toml::Value>,
    boundary: Option<toml::Value>,
    time: RawTime,
    camera: RawCamera,
    #[serde(default)]
    render: RawRender,
    #[serde(default)]
    output: Outputs,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDomain {
    min: [f32; 3],
    max: [f32; 3],
    /// Axes along which the domain wraps around ("x", "y", "z"): no walls there.
    #[serde(default)]
    periodic: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBox {
    min: [f32; 3],
    max: [f32; 3],
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParticles {
    spacing: f32,
    /// Kernel radius h in metres; give this or `kernel_radius_factor`, not both.
    kernel_radius: Option<f32>,
    /// Kernel radius as a multiple of the spacing.
    kernel_radius_factor: Option<f32>,
    /// "muller" (default) or "wendland".
    #[serde(default)]
    kernel: SmoothingKernel,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFluid {
    min: [f32; 3],
    max: [f32; 3],
    #[serde(default)]
    velocity: [f32; 3],
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMaterial {
    rest_density: f32,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTime {
    dt: f32,
    duration: f32,
    frame_rate: f32,
    adaptive: Option<AdaptiveTimeStep>,
}

/// `[time.adaptive]`: the step follows the CFL condition, with `time.dt` as its largest size.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveTimeStep {
    /// lambda in dt <= lambda h / (c + v_max); default 0.4.
    #[serde(default = "default_cfl")]
    pub cfl: f32,
    /// dt <= force_factor sqrt(h / a_max); default 0.25.
    #[serde(default = "default_force_factor")]
    pub force_factor: f32,
    /// dt <= viscous_factor h^2 / nu for the Müller viscosity (nu = mu / rho0); default 0.125.
    #[serde(default = "default_viscous_factor")]
    pub viscous_factor: f32,
    /// The step never falls below this, s; default 1e-6.
    #[serde(default = "default_min_dt")]
    pub min_dt: f32,
}

fn default_cfl() -> f32 {
    0.4
}
fn default_force_factor() -> f32 {
    0.25
}
fn default_viscous_factor() -> f32 {
    0.125
}
fn default_min_dt() -> f32 {
    1e-6
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    position: [f32; 3],
    target: [f32; 3],
    #[serde(default = "default_up")]
    up: [f32; 3],
    #[serde(default = "default_fov")]
    fov_degrees: f32,
    #[serde(default = "default_width")]
    width: u32,
    #[serde(default = "default_height")]
    height: u32,
}

#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawRender {
    background: Option<[f32; 3]>,
    /// Pressure shown darkest; defaults to rho0 * |g| * fluid height.
    pressure_max: Option<f32>,
    /// Speed shown lightest; defaults to sqrt(2 |g| fluid height).
    speed_max: Option<f32>,
    /// Sphere radius as a multiple of the spacing.
    radius_factor: Option<f32>,
}

/// Which files a run writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    #[serde(default = "default_true")]
    pub png: bool,
    #[serde(default = "default_true")]
    pub gif: bool,
    #[serde(default = "default_true")]
    pub vtk: bool,
    #[serde(default = "default_true")]
    pub ply: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Self {
            png: true,
            gif: true,
            vtk: true,
            ply: true,
        }
    }
}

impl Outputs {
    pub fn any_image(&self) -> bool {
        self.png || self.gif
    }
}

fn default_true() -> bool {
    true
}
fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f32 {
    45.0
}
fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FluidBlock {
    pub region: Aabb,
    pub velocity: Vec3,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub rest_density: f32,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    pub position: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub fov_degrees: f32,
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    pub background: Vec3,
    pub pressure_max: f32,
    pub speed_max: f32,
    pub radius_factor: f32,
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub source: PathBuf,
    pub domain: Aabb,
    /// Axes (x, y, z) along which the domain wraps around instead of having walls.
    pub periodic: [bool; 3],
    pub spacing: f32,
    pub kernel_radius: f32,
    /// The smoothing kernel of density and forces.
    pub kernel: SmoothingKernel,
    pub fluids: Vec<FluidBlock>,
    /// Static boxes sampled with boundary particles; no fluid is created in or next to them.
    pub obstacles: Vec<Aabb>,
    pub material: Material,
    pub effects: Effects,
    /// The fixed step, or with `adaptive` the largest step.
    pub dt: f32,
    pub adaptive: Option<AdaptiveTimeStep>,
    pub duration: f32,
    pub frame_rate: f32,
    pub camera: Camera,
    pub render: RenderSettings,
    pub outputs: Outputs,
}

/// Obstacle boxes a scene may hold.
pub const MAX_OBSTACLES: usize = 16;

/// The largest image side we accept; larger textures exceed common adapter limits.
pub const MAX_IMAGE_SIDE: u32 = 8192;

/// Iterations a DFSPH solve may record per step (each is three dispatches).
pub const MAX_DFSPH_ITERATIONS: u32 = 1000;

/// The widest kernel, in particle spacings, that DFSPH accepts: its unrelaxed Jacobi solves
/// (divergence, and the incompressible constant-density one) diverge at 2.5 spacings within
/// 0.02 s of the tank (the incompressible solve is already unsteady at 2.25).
pub const MAX_DFSPH_KERNEL_RATIO: f32 = 2.0;

impl Scene {
    /// Whether a point lies inside an obstacle or closer than `margin` to one.
    pub fn in_obstacle(&self, p: Vec3, margin: f32) -> bool {
        self.obstacles
            .iter()
            .any(|b| p.cmpgt(b.min - margin).all() && p.cmplt(b.max + margin).all())
    }

    /// Loads and validates a scene file.
    pub fn load(path: &Path) -> Result<Self> {
        Self::load_from(crate::bundled::Source::Files, path)
    }

    /// Loads and validates a scene from the file system or the bundled copies.
    pub fn load_from(source: crate::bundled::Source, path: &Path) -> Result<Self> {
        Self::from_toml(&source.read(path)?, path)
    }

    /// The bundled default dam break.
    pub fn default_scene() -> Self {
        Self::load_from(
            crate::bundled::Source::Bundled,
            Path::new(crate::bundled::DEFAULT_SCENE),
        )
        .expect("the bundled default scene is valid")
    }

    /// Parses and validates scene text; `path` is used for messages and the default name.
    pub fn from_toml(text: &str, path: &Path) -> Result<Self> {
        let raw: RawScene = toml::from_str(text).map_err(|e| Error::SceneParse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Validator { path, text }.scene(raw)
    }

    /// Number of output frames for the scene's duration (frame 0 is the initial state).
    pub fn frame_count(&self) -> u32 {
        (self.duration * self.frame_rate + 1e-4).floor() as u32 + 1
    }

    /// Steps from the start to output frame `frame`, rounded so that frame times follow
    /// `frame / frame_rate` without drift.
    pub fn steps_until_frame(&self, frame: u32) -> u64 {
        (frame as f64 / self.frame_rate as f64 / self.dt as f64).round() as u64
    }

    /// Overrides the image size (the CLI's `--size`).
    pub fn set_image_size(&mut self, width: u32, height: u32) -> Result<()> {
        let validator = Validator {
            path: &self.source,
            text: "",
        };
        validator.image_side("camera.width", width)?;
        validator.image_side("camera.height", height)?;
        self.camera.width = width;
        self.camera.height = height;
        Ok(())
    }

    /// Sets the duration so that exactly `frames` output frames are written (the CLI's `--frames`).
    pub fn set_frame_count(&mut self, frames: u32) -> Result<()> {
        if frames == 0 {
            return Err(Error::InvalidOption {
                option: "--frames".into(),
                problem: "must be at least 1".into(),
            });
        }
        self.duration = (frames - 1) as f32 / self.frame_rate;
        Ok(())
    }
}

struct Validator<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Validator<'_> {
    fn invalid(&self, key: &str, problem: impl Into<String>) -> Error {
        Error::SceneInvalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            problem: problem.into(),
        }
    }

    fn positive(&self, key: &str, value: f32) -> Result<f32> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, format!("must be a positive number, got {value}")))
        }
    }

    fn non_negative(&self, key: &str, value: f32) -> Result<f32> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, format!("must be zero or positive, got {value}")))
        }
    }

    fn finite3(&self, key: &str, v: [f32; 3]) -> Result<Vec3> {
        if v.iter().all(|c| c.is_finite()) {
            Ok(Vec3::from(v))
        } else {
            Err(self.invalid(key, format!("must hold three finite numbers, got {v:?}")))
        }
    }

    fn image_side(&self, key: &str, value: u32) -> Result<u32> {
        if (1..=MAX_IMAGE_SIDE).contains(&value) {
            Ok(value)
        } else {
            Err(self.invalid(
                key,
                format!("must be between 1 and {MAX_IMAGE_SIDE} pixels, got {value}"),
            ))
        }
    }

    /// Types an effect table; errors name the effect, its method and the table's line.
    fn effect<T: serde::de::DeserializeOwned>(
        &self,
        key: &str,
        value: toml::Value,
        methods: &str,
    ) -> Result<T> {
        let method = value
            .get("method")
            .and_then(|m| m.as_str())
            .map(str::to_string);
        T::deserialize(value).map_err(|e| {
            let message = e.to_string().trim_end().replace('\n', " ");
            let at = self
                .text
                .lines()
                .position(|l| l.trim_start().starts_with(&format!("[{key}]")))
                .map(|line| format!(" (table at line {})", line + 1))
                .unwrap_or_default();
            let problem = match method {
                Some(m) if !message.contains("unknown variant") => {
                    format!("with method \"{m}\": {message}{at}")
                }
                _ => format!("{message}{at}; `method` must be one of {methods}"),
            };
            self.invalid(key, problem)
        })
    }

    fn effects(&self, raw: &RawScene) -> Result<Effects> {
        let pressure: PressureModel = match raw.pressure.clone() {
            Some(v) => self.effect("pressure", v, "yan, ideal_gas, tait, dfsph")?,
            None => {
                return Err(self.invalid(
                    "pressure",
                    "is missing: add a [pressure] table with method = \"yan\" or \"ideal_gas\" and a stiffness",
                ))
            }
        };
        match pressure {
            PressureModel::Yan(p) | PressureModel::IdealGas(p) => {
                self.positive("pressure.stiffness", p.stiffness)?;
            }
            PressureModel::Tait(t) => {
                self.positive("pressure.speed_of_sound", t.speed_of_sound)?;
            }
            PressureModel::Dfsph(d) => {
                self.positive("pressure.density_tolerance", d.density_tolerance)?;
                self.positive("pressure.divergence_tolerance", d.divergence_tolerance)?;
                if let Some(c) = d.speed_of_sound {
                    self.positive("pressure.speed_of_sound", c)?;
                }
                if !(1..=MAX_DFSPH_ITERATIONS).contains(&d.max_iterations) {
                    return Err(self.invalid(
                        "pressure.max_iterations",
                        format!(
                            "must be between 1 and {MAX_DFSPH_ITERATIONS}, got {}",
                            d.max_iterations
                        ),
                    ));
                }
                if d.min_iterations > d.max_iterations {
                    return Err(self.invalid(
                        "pressure.min_iterations",
                        format!(
                            "must be at most max_iterations ({}), got {}",
                            d.max_iterations, d.min_iterations
                        ),
                    ));
                }
            }
        }
        let viscosity: Option<Viscosity> = match raw.viscosity.clone() {
            Some(v) => Some(self.effect("viscosity", v, "muller, xsph, artificial")?),
            None => None,
        };
        match viscosity {
            Some(Viscosity::Muller(v)) => {
                self.non_negative("viscosity.mu", v.mu)?;
            }
            Some(Viscosity::Xsph(v)) if !(0.0..=1.0).contains(&v.epsilon) => {
                return Err(self.invalid(
                    "viscosity.epsilon",
                    format!("must be between 0 and 1, got {}", v.epsilon),
                ));
            }
            Some(Viscosity::Artificial(v)) => {
                self.non_negative("viscosity.alpha", v.alpha)?;
                match v.speed_of_sound {
                    Some(c) => {
                        self.positive("viscosity.speed_of_sound", c)?;
                    }
                    None if pressure.dfsph().is_some() => {
                        return Err(self.invalid(
                            "viscosity.speed_of_sound",
                            "is needed with [pressure] method = \"dfsph\", which has no speed of sound of its own: give the c of alpha c h (about ten times the flow's peak speed)",
                        ))
                    }
                    None => {}
                }
            }
            Some(Viscosity::Xsph(_)) | None => {}
        }
        let surface_tension: Option<SurfaceTension> = match raw.surface_tension.clone() {
            Some(v) => Some(self.effect("surface_tension", v, "akinci")?),
            None => None,
        };
        if let Some(t) = surface_tension {
            self.non_negative("surface_tension.gamma", t.gamma())?;
        }
        let gravity: Option<Gravity> = match raw.gravity.clone() {
            Some(v) => Some(self.effect("gravity", v, "(none: give `acceleration`)")?),
            None => None,
        };
        if let Some(g) = gravity {
            self.finite3("gravity.acceleration", g.acceleration)?;
        }
        let damping: Option<Damping> = match raw.damping.clone() {
            Some(v) => Some(self.effect("damping", v, "(none: give `rate` and `until`)")?),
            None => None,
        };
        if let Some(d) = damping {
            self.non_negative("damping.rate", d.rate)?;
            self.non_negative("damping.until", d.until)?;
        }
        let gradient_correction: Option<GradientCorrection> = match raw.gradient_correction.clone()
        {
            Some(v) => Some(self.effect("gradient_correction", v, "particle, symmetric")?),
            None => None,
        };
        if let Some(c) = gradient_correction {
            let d = c.min_determinant();
            if !(d > 0.0 && d < 1.0) {
                return Err(self.invalid(
                    "gradient_correction.min_determinant",
                    format!("must be between 0 and 1 (exclusive), got {d}"),
                ));
            }
        }
        let boundary: BoundaryMethod =
            match raw.boundary.clone() {
                Some(v) => self.effect("boundary", v, "impulse, particles, dummy_particles")?,
                None => return Err(self.invalid(
                    "boundary",
                    "is missing: add a [boundary] table with method = \"impulse\", \"particles\" or \"dummy_particles\"",
                )),
            };
        match boundary {
            BoundaryMethod::Impulse(b) => {
                if !(0.0..=1.0).contains(&b.restitution) {
                    return Err(self.invalid(
                        "boundary.restitution",
                        format!("must be between 0 and 1, got {}", b.restitution),
                    ));
                }
                if let Some(scale) = b.wall_density_scale {
                    self.non_negative("boundary.wall_density_scale", scale)?;
                }
            }
            BoundaryMethod::Particles(b) => {
                self.non_negative("boundary.friction", b.friction)?;
                if let Some(scale) = b.volume_scale {
                    self.positive("boundary.volume_scale", scale)?;
                }
            }
            BoundaryMethod::DummyParticles(_) => {
                if pressure.dfsph().is_some() {
                    return Err(self.invalid(
                        "boundary.method",
                        "\"dummy_particles\" extrapolates the pressure of an equation of state; with [pressure] method = \"dfsph\" use method = \"particles\" with sampling = \"lattice\"",
                    ));
                }
            }
        }
        Ok(Effects {
            pressure,
            viscosity,
            surface_tension,
            gravity,
            damping,
            gradient_correction,
            boundary,
        })
    }

    /// `domain.periodic`: each axis at most once, and a length that holds a whole number of
    /// particle spacings (so the lattice continues across the seam) and at least three kernel
    /// radii (so a particle's neighbour cells across the seam are distinct).
    fn periodic(
        &self,
        axes: &[String],
        domain: Aabb,
        spacing: f32,
        kernel_radius: f32,
    ) -> Result<[bool; 3]> {
        let key = "domain.periodic";
        let mut periodic = [false; 3];
        for name in axes {
            let axis = match name.as_str() {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                other => {
                    return Err(self.invalid(
                        key,
                        format!("names axes \"x\", \"y\" or \"z\", got {other:?}"),
                    ))
                }
            };
            if periodic[axis] {
                return Err(self.invalid(key, format!("names {name:?} twice")));
            }
            periodic[axis] = true;
            let length = domain.size()[axis];
            let layers = length / spacing;
            if (layers - layers.round()).abs() > 1e-3 {
                return Err(self.invalid(
                    key,
                    format!(
                        "needs the domain's {name} length ({length}) to be a whole number of particle spacings ({spacing}), got {layers:.3}"
                    ),
                ));
            }
            if length < 3.0 * kernel_radius - 1e-6 {
                return Err(self.invalid(
                    key,
                    format!(
                        "needs the domain's {name} length ({length}) to be at least three kernel radii ({})",
                        3.0 * kernel_radius
                    ),
                ));
            }
        }
        Ok(periodic)
    }

    fn aabb(&self, key: &str, raw: &RawBox) -> Result<Aabb> {
        let min = self.finite3(&format!("{key}.min"), raw.min)?;
        let max = self.finite3(&format!("{key}.max"), raw.max)?;
        if !(max.cmpgt(min).all()) {
            return Err(self.invalid(
                key,
                format!("needs max > min on every axis, got min {min:?} and max {max:?}"),
            ));
        }
        Ok(Aabb { min, max })
    }

    fn scene(&self, raw: RawScene) -> Result<Scene> {
        let name = match raw.name.clone() {
            Some(name) => {
                let valid = !name.is_empty()
                    && name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
                if !valid {
                    return Err(self.invalid(
                        "name",
                        format!("must be letters, digits, '_' or '-' (it names the output folder), got {name:?}"),
                    ));
                }
                name
            }
            None => self
                .path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("scene")
                .to_string(),
        };

        let domain = self.aabb(
            "domain",
            &RawBox {
                min: raw.domain.min,
                max: raw.domain.max,
            },
        )?;
        let spacing = self.positive("particles.spacing", raw.particles.spacing)?;
        let kernel_radius = match (
            raw.particles.kernel_radius,
            raw.particles.kernel_radius_factor,
        ) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "particles.kernel_radius",
                    "and `particles.kernel_radius_factor` are both given; give one of them",
                ))
            }
            (Some(h), None) => self.positive("particles.kernel_radius", h)?,
            (None, Some(f)) => self.positive("particles.kernel_radius_factor", f)? * spacing,
            (None, None) => 2.0 * spacing,
        };
        if kernel_radius < spacing {
            return Err(self.invalid(
                "particles.kernel_radius",
                format!(
                    "must be at least the spacing ({spacing}) so particles see their neighbours, got {kernel_radius}"
                ),
            ));
        }
        let smallest_side = domain.size().min_element();
        if kernel_radius > smallest_side {
            return Err(self.invalid(
                "particles.kernel_radius",
                format!("must not exceed the domain's smallest side ({smallest_side}), got {kernel_radius}"),
            ));
        }

        let periodic = self.periodic(&raw.domain.periodic, domain, spacing, kernel_radius)?;

        if raw.fluids.is_empty() {
            return Err(self.invalid("fluid", "needs at least one [[fluid]] block"));
        }
        let mut fluids = Vec::with_capacity(raw.fluids.len());
        for (i, block) in raw.fluids.iter().enumerate() {
            let key = format!("fluid[{i}]");
            let region = self.aabb(
                &key,
                &RawBox {
                    min: block.min,
                    max: block.max,
                },
            )?;
            let inside = region.min.cmpge(domain.min).all() && region.max.cmple(domain.max).all();
            if !inside {
                return Err(self.invalid(
                    &key,
                    format!(
                        "lies outside the domain: block {:?}..{:?}, domain {:?}..{:?}",
                        region.min, region.max, domain.min, domain.max
                    ),
                ));
            }
            if region.size().min_element() < spacing {
                return Err(self.invalid(
                    &key,
                    format!("is thinner than one particle spacing ({spacing}) on some axis"),
                ));
            }
            let velocity = self.finite3(&format!("{key}.velocity"), block.velocity)?;
            fluids.push(FluidBlock { region, velocity });
        }

        let material = Material {
            rest_density: self.positive("material.rest_density", raw.material.rest_density)?,
        };
        let effects = self.effects(&raw)?;
        // DFSPH's unrelaxed Jacobi solves lose their footing in wider neighbourhoods: the tank
        // blows up within 0.02 s at 2.5 spacings (the divergence solve, and the incompressible
        // density solve; measured, docs/validation.md).
        let kernel_ratio = kernel_radius / spacing;
        if effects.pressure.dfsph().is_some() && kernel_ratio > MAX_DFSPH_KERNEL_RATIO + 1e-4 {
            let key = if raw.particles.kernel_radius.is_some() {
                "particles.kernel_radius"
            } else {
                "particles.kernel_radius_factor"
            };
            return Err(self.invalid(
                key,
                format!(
                    "may be at most {MAX_DFSPH_KERNEL_RATIO} particle spacings with [pressure] method = \"dfsph\" (its Jacobi solves diverge in wider neighbourhoods), got {kernel_ratio:.3} spacings"
                ),
            ));
        }
        if effects.pressure.dfsph().is_some() && raw.particles.kernel != SmoothingKernel::Muller {
            return Err(self.invalid(
                "particles.kernel",
                "must be \"muller\" with [pressure] method = \"dfsph\" (its solves are written for the poly6 density and spiky force gradients)",
            ));
        }
        let mut obstacles = Vec::new();
        for (i, raw_box) in raw.obstacles.iter().enumerate() {
            let key = format!("obstacle[{i}]");
            let b = self.aabb(&key, raw_box)?;
            if !(b.min.cmpge(domain.min).all() && b.max.cmple(domain.max).all()) {
                return Err(self.invalid(&key, "lies outside the domain"));
            }
            if !effects.boundary.has_particles() {
                return Err(self.invalid(
                    &key,
                    "needs a boundary made of particles: set [boundary] method = \"dummy_particles\" or \"particles\"",
                ));
            }
            if obstacles.len() == MAX_OBSTACLES {
                return Err(self.invalid(&key, format!("at most {MAX_OBSTACLES} obstacles")));
            }
            obstacles.push(b);
        }

        let dt = self.positive("time.dt", raw.time.dt)?;
        let duration = self.non_negative("time.duration", raw.time.duration)?;
        let frame_rate = self.positive("time.frame_rate", raw.time.frame_rate)?;
        if dt > 1.0 / frame_rate {
            return Err(self.invalid(
                "time.dt",
                format!(
                    "must not exceed one frame (1 / time.frame_rate = {}), got {dt}",
                    1.0 / frame_rate
                ),
            ));
        }

        if let Some(a) = raw.time.adaptive {
            for (key, v) in [
                ("time.adaptive.cfl", a.cfl),
                ("time.adaptive.force_factor", a.force_factor),
                ("time.adaptive.viscous_factor", a.viscous_factor),
            ] {
                if !(v > 0.0 && v <= 1.0) {
                    return Err(self.invalid(key, format!("must be in (0, 1], got {v}")));
                }
            }
            let min_dt = self.positive("time.adaptive.min_dt", a.min_dt)?;
            if min_dt > dt {
                return Err(self.invalid(
                    "time.adaptive.min_dt",
                    format!("must not exceed time.dt ({dt}), got {min_dt}"),
                ));
            }
        }

        let position = self.finite3("camera.position", raw.camera.position)?;
        let target = self.finite3("camera.target", raw.camera.target)?;
        let up = self.finite3("camera.up", raw.camera.up)?;
        let forward = target - position;
        if forward.length() < 1e-6 {
            return Err(self.invalid("camera.target", "must differ from camera.position"));
        }
        if forward.normalize().cross(up).length() < 1e-4 {
            return Err(self.invalid("camera.up", "must not be parallel to the viewing direction"));
        }
        let fov = raw.camera.fov_degrees;
        if !(fov > 1.0 && fov < 179.0) {
            return Err(self.invalid(
                "camera.fov_degrees",
                format!("must be between 1 and 179 degrees, got {fov}"),
            ));
        }
        let camera = Camera {
            position,
            target,
            up,
            fov_degrees: fov,
            width: self.image_side("camera.width", raw.camera.width)?,
            height: self.image_side("camera.height", raw.camera.height)?,
        };

        // Colour scales default to the hydrostatic pressure and free-fall speed of the tallest block.
        let fluid_height = fluids
            .iter()
            .map(|f| f.region.size().y)
            .fold(0.0f32, f32::max)
            .max(spacing);
        let g = effects.gravity_vector().length();
        let fastest_block = fluids
            .iter()
            .map(|f| f.velocity.length())
            .fold(0.0f32, f32::max);
        let default_speed_max = (2.0 * g * fluid_height)
            .sqrt()
            .max(1.5 * fastest_block)
            .max(0.1);
        let render = RenderSettings {
            background: match raw.render.background {
                Some(b) => {
                    let b = self.finite3("render.background", b)?;
                    if !(b.cmpge(Vec3::ZERO).all() && b.cmple(Vec3::ONE).all()) {
                        return Err(self.invalid(
                            "render.background",
                            "needs red, green, blue each between 0 and 1",
                        ));
                    }
                    b
                }
                None => Vec3::new(0.08, 0.08, 0.1),
            },
            pressure_max: match raw.render.pressure_max {
                Some(p) => self.positive("render.pressure_max", p)?,
                // Hydrostatic pressure of the tallest block, or without gravity the dynamic
                // pressure of the fastest motion.
                None if g > 0.0 => material.rest_density * g * fluid_height,
                None => material.rest_density * default_speed_max * default_speed_max,
            },
            speed_max: match raw.render.speed_max {
                Some(s) => self.positive("render.speed_max", s)?,
                None => default_speed_max,
            },
            radius_factor: match raw.render.radius_factor {
                Some(r) => self.positive("render.radius_factor", r)?,
                None => 0.5,
            },
        };

        Ok(Scene {
            name,
            source: self.path.to_path_buf(),
            domain,
            periodic,
            spacing,
            kernel_radius,
            kernel: raw.particles.kernel,
            fluids,
            obstacles,
            material,
            effects,
            dt,
            adaptive: raw.time.adaptive,
            duration,
            frame_rate,
            camera,
            render,
            outputs: raw.output,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_parses() {
        let scene = Scene::default_scene();
        assert_eq!(scene.name, "dam_break");
        assert!(scene.frame_count() > 1);
    }

    #[test]
    fn frames_override_sets_duration() {
        let mut scene = Scene::default_scene();
        scene.set_frame_count(5).unwrap();
        assert_eq!(scene.frame_count(), 5);
        assert!(scene.set_frame_count(0).is_err());
    }
}
