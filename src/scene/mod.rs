//! Scene files: the TOML schema, its validation and the derived quantities a run needs.
//!
//! Parsing is strict: unknown keys are errors (the TOML parser names key, line and column), and
//! every value is checked with a message that names the file, the key and what would be valid.

pub mod camera_moves;
pub mod damping_zone;
pub mod effects;
pub mod fluid_shape;
mod fluid_sites;
pub mod mesh;
pub mod motion;
pub mod probes;
mod raw;
pub mod reference;
#[cfg(test)]
mod rejections;
mod render_settings;
mod schema;
pub mod solid;
mod solid_paths;
mod validate;
mod validator;

use std::path::{Path, PathBuf};

use glam::Vec3;
use serde::Deserialize;

use crate::error::{Error, Result};
pub use camera_moves::{CameraKey, CameraMoves};
pub use effects::{
    AkinciSurfaceTension, ArtificialViscosity, BoundaryMethod, BoundarySampling, Damping,
    DfsphParams, DummyBoundary, Effects, EquationOfStateParams, GradientCorrection,
    GradientCorrectionParams, GradientNormalisation, Gravity, ImpulseBoundary, MullerViscosity,
    ParticleBoundary, PressureForce, PressureModel, SamplePressure, Slip, SmoothingKernel,
    SurfaceTension, TaitParams, Viscosity, WallPressure, XsphViscosity,
};
pub use probes::{Probe, ProbeKind, Probes};
use raw::RawScene;
pub use render_settings::{ColourBy, RenderSettings, RenderStyle};
use validator::Validator;

/// `[time.adaptive]`: the step follows the CFL condition, with `time.dt` as its largest size.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveTimeStep {
    /// lambda in dt <= lambda h / (c + v_max); default 0.4.
    #[serde(default = "default_cfl")]
    #[schemars(extend("exclusiveMinimum" = 0, "maximum" = 1))]
    pub cfl: f32,
    /// dt <= force_factor sqrt(h / a_max); default 0.25.
    #[serde(default = "default_force_factor")]
    #[schemars(extend("exclusiveMinimum" = 0, "maximum" = 1))]
    pub force_factor: f32,
    /// dt <= viscous_factor h^2 / nu for the Müller viscosity (nu = mu / rho0); default 0.125.
    #[serde(default = "default_viscous_factor")]
    #[schemars(extend("exclusiveMinimum" = 0, "maximum" = 1))]
    pub viscous_factor: f32,
    /// The step never falls below this, s; default 1e-6.
    #[serde(default = "default_min_dt")]
    #[schemars(extend("exclusiveMinimum" = 0))]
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

impl Default for AdaptiveTimeStep {
    /// The values a `[time.adaptive]` table with no field gets.
    fn default() -> Self {
        Self {
            cfl: default_cfl(),
            force_factor: default_force_factor(),
            viscous_factor: default_viscous_factor(),
            min_dt: default_min_dt(),
        }
    }
}

/// Which files a run writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Each frame as frames/frame_NNNNN.png.
    #[serde(default = "default_true")]
    pub png: bool,
    /// All frames as one NAME.gif.
    #[serde(default = "default_true")]
    pub gif: bool,
    /// Each frame's particles as vtk/frame_NNNNN.vtu, with NAME.pvd for ParaView.
    #[serde(default = "default_true")]
    pub vtk: bool,
    /// Each frame's particles as ply/frame_NNNNN.ply.
    #[serde(default = "default_true")]
    pub ply: bool,
    /// A surface mesh per frame (`[surface]`), `.vtu` series with its `.pvd` and PLY.
    #[serde(default)]
    pub surface: bool,
    /// Write `restart.bin` (for `wgsph run --resume`) after every this many frames; 0: never.
    #[serde(default = "default_restart_interval")]
    pub restart_interval: u32,
}

fn default_restart_interval() -> u32 {
    1
}

impl Default for Outputs {
    fn default() -> Self {
        Self {
            png: true,
            gif: true,
            vtk: true,
            ply: true,
            surface: false,
            restart_interval: default_restart_interval(),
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
/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    /// Whether `p` lies in the box, its faces included.
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The box risen along +y at `speed` (m/s) for `t` seconds.
    pub fn risen(&self, speed: f32, t: f32) -> Aabb {
        let rise = Vec3::new(0.0, speed * t, 0.0);
        Aabb {
            min: self.min + rise,
            max: self.max + rise,
        }
    }

    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FluidBlock {
    /// The box it fills, or its mesh's bounds.
    pub region: Aabb,
    pub velocity: Vec3,
    /// The closed mesh it fills, if it is one (`[[fluid]] mesh`).
    pub shape: Option<fluid_shape::FluidShape>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub rest_density: f32,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// Where it stands (with an orbit, where the orbit starts).
    pub position: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub fov_degrees: f32,
    pub width: u32,
    pub height: u32,
    /// Key frames or an orbit; `Camera::at` gives the pose at a time.
    pub moves: CameraMoves,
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
    /// How the force kernel's gradient is normalised.
    pub gradient: GradientNormalisation,
    pub fluids: Vec<FluidBlock>,
    /// Boxes sampled with boundary particles; no fluid is created in or next to them. Each
    /// stands where it is given at t = 0.
    pub obstacles: Vec<Aabb>,
    /// Per obstacle, the speed (m/s) at which it rises along +y from t = 0, lifted out of the
    /// flow as a dam-break gate is; 0 for a static obstacle.
    pub obstacle_lift_speeds: Vec<f32>,
    /// Walls from closed meshes (`[[solid]]`); no fluid is created in or next to them.
    pub solids: Vec<solid::Solid>,
    /// Absorbing ends (`[[damping_zone]]`).
    pub damping_zones: Vec<damping_zone::DampingZone>,
    /// Whether the domain's faces are walls; without, the solids hold the fluid and the
    /// domain is the grid's extent.
    pub domain_walls: bool,
    pub material: Material,
    pub effects: Effects,
    /// The fixed step, or with `adaptive` the largest step.
    pub dt: f32,
    pub adaptive: Option<AdaptiveTimeStep>,
    pub duration: f32,
    /// The exact frame count `--frames` asked for, which `duration` (an f32) cannot hold at
    /// every size.
    pub frames: Option<u32>,
    pub frame_rate: f32,
    pub camera: Camera,
    pub render: RenderSettings,
    pub outputs: Outputs,
    /// What `[probes]` samples; None: no probe, no pass, no buffer.
    pub probes: Option<Probes>,
    /// How `[output] surface` meshes the fluid.
    pub surface: SurfaceSettings,
}

/// `[surface]`: the surface mesh of each frame (splashsurf_lib's marching cubes over an SPH
/// density of the particles).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSettings {
    /// The surface is where the particles' density falls to this share of the rest density.
    #[serde(default = "default_iso_level")]
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub iso_level: f32,
    /// The marching cubes' cell edge, in particle spacings.
    #[serde(default = "default_cell_size")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub cell_size: f32,
    /// The density kernel's reach, in particle spacings.
    #[serde(default = "default_kernel_spacings")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub kernel_radius: f32,
    /// Laplacian smoothing iterations of the mesh (each moves a vertex halfway to its
    /// neighbours' mean; it shrinks the volume a little).
    #[serde(default)]
    #[schemars(range(max = 1000))]
    pub smoothing: u32,
}

fn default_iso_level() -> f32 {
    0.6
}

fn default_cell_size() -> f32 {
    0.5
}

fn default_kernel_spacings() -> f32 {
    2.0
}

impl Default for SurfaceSettings {
    fn default() -> Self {
        Self {
            iso_level: default_iso_level(),
            cell_size: default_cell_size(),
            kernel_radius: default_kernel_spacings(),
            smoothing: 0,
        }
    }
}

/// A scene's obstacles as they move: each box where it stands at t = 0 and its lift speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleMotion {
    boxes: Vec<Aabb>,
    lift_speeds: Vec<f32>,
}

impl ObstacleMotion {
    /// Every obstacle where it stands at simulated time `t`.
    pub fn at(&self, t: f32) -> Vec<Aabb> {
        self.boxes
            .iter()
            .zip(&self.lift_speeds)
            .map(|(b, &v)| b.risen(v, t))
            .collect()
    }
}

/// Obstacle boxes a scene may hold.
pub const MAX_OBSTACLES: usize = 16;

/// The largest image side a scene may ask for (the GIF's own limit); the adapter's, often
/// lower, is checked when a run starts.
pub const MAX_IMAGE_SIDE: u32 = 65535;

/// The longest line of a parser's message that an error repeats (it quotes the scene's line).
pub const MAX_EXCERPT_LINE: usize = 160;

/// `message` with each line cut to `MAX_EXCERPT_LINE` characters, so a huge line in a scene
/// file does not flood the terminal.
fn excerpt(message: &str) -> String {
    message
        .lines()
        .map(|line| match line.char_indices().nth(MAX_EXCERPT_LINE) {
            Some((cut, _)) => format!(
                "{} ... ({} more characters)",
                &line[..cut],
                line[cut..].chars().count()
            ),
            None => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The most fluid particles a scene may hold (far beyond any adapter's buffers; it bounds what
/// validation and the plan walk).
pub const MAX_PARTICLES: u64 = 100_000_000;

/// The most frames a run may have without `--allow-long-run`.
pub const MAX_FRAMES: u64 = 10_000_000;
/// The most steps a run may take without `--allow-long-run`.
pub const MAX_STEPS: u64 = 1_000_000_000;
/// The most steps one frame may take: the step count of a submission is a u32.
pub const MAX_STEPS_PER_FRAME: f64 = 2_147_483_648.0;
/// The most marching-cubes cells `[surface] cell_size` may lay over the domain.
pub const MAX_SURFACE_CELLS: f64 = 1.0e9;

/// Iterations a DFSPH solve may record per step (each is three dispatches).
pub const MAX_DFSPH_ITERATIONS: u32 = 1000;

/// The widest kernel, in particle spacings, that DFSPH accepts: its unrelaxed Jacobi solves
/// (divergence, and the incompressible constant-density one) diverge at 2.5 spacings within
/// 0.02 s of the tank (the incompressible solve is already unsteady at 2.25).
pub const MAX_DFSPH_KERNEL_RATIO: f32 = 2.0;

impl Scene {
    /// Obstacle `k` at simulated time `t`: lifted obstacles risen by their speed times t.
    pub fn obstacle_at(&self, k: usize, t: f32) -> Aabb {
        self.obstacles[k].risen(self.obstacle_lift_speed(k), t)
    }

    /// Obstacle `k`'s lift speed (m/s); 0 for a static one, and for an obstacle a scene built
    /// in code added without one.
    pub fn obstacle_lift_speed(&self, k: usize) -> f32 {
        self.obstacle_lift_speeds.get(k).copied().unwrap_or(0.0)
    }

    /// Every obstacle's lift speed, in obstacle order.
    pub fn obstacle_lift_speeds_all(&self) -> Vec<f32> {
        (0..self.obstacles.len())
            .map(|k| self.obstacle_lift_speed(k))
            .collect()
    }

    /// Whether any obstacle is lifted.
    pub fn has_lifted_obstacles(&self) -> bool {
        self.obstacle_lift_speeds.iter().any(|&v| v > 0.0)
    }

    /// The obstacles and their lift speeds, to place them at any time; None unless one is
    /// lifted (the others never move).
    pub fn obstacle_motion(&self) -> Option<ObstacleMotion> {
        self.has_lifted_obstacles().then(|| ObstacleMotion {
            boxes: self.obstacles.clone(),
            lift_speeds: self.obstacle_lift_speeds_all(),
        })
    }

    /// Whether a point lies inside an obstacle (where it stands at t = 0) or closer than
    /// `margin` to one.
    pub fn in_obstacle(&self, p: Vec3, margin: f32) -> bool {
        self.obstacles
            .iter()
            .any(|b| p.cmpgt(b.min - margin).all() && p.cmplt(b.max + margin).all())
    }

    /// Whether anything holds the fluid: the domain's faces (walls, not all periodic), an
    /// obstacle or a solid.
    pub fn has_walls(&self) -> bool {
        (self.domain_walls && !self.periodic.iter().all(|&p| p))
            || !self.obstacles.is_empty()
            || !self.solids.is_empty()
    }

    /// Whether a solid moves on a path (`[solid.motion]`).
    pub fn has_moving_solids(&self) -> bool {
        self.solids.iter().any(|s| s.motion.is_some())
    }

    /// Whether wall particles move: a solid on a path, on a boundary made of particles.
    pub fn has_moving_walls(&self) -> bool {
        self.effects.boundary.has_particles() && self.has_moving_solids()
    }

    /// Whether a fluid lattice site at `p` is taken by an obstacle (or lies within
    /// `obstacle_margin` of one) or by a solid (or lies closer to it than half a spacing).
    pub fn displaces_fluid(&self, p: Vec3, obstacle_margin: f32) -> bool {
        self.in_obstacle(p, obstacle_margin) || solid::occupies(self, p)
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
            message: excerpt(e.to_string().trim_end()),
        })?;
        Validator {
            path,
            text,
            schema: reference::schema(),
        }
        .scene(raw)
    }

    /// Number of output frames for the scene's duration (frame 0 is the initial state).
    pub fn frame_count(&self) -> u32 {
        self.frames.unwrap_or_else(|| {
            ((self.duration * self.frame_rate + 1e-4).floor() as u32).saturating_add(1)
        })
    }

    /// The frames and steps a run of the scene takes, in f64 so that no count wraps.
    pub fn run_length(&self) -> (f64, f64) {
        let frames = self.frame_count() as f64;
        let steps = (frames - 1.0) / self.frame_rate as f64 / self.dt as f64;
        (frames, steps)
    }

    /// Refuses a run past the sane bounds (`MAX_FRAMES`, `MAX_STEPS`): almost always a typo in
    /// `time.duration` or `time.dt`. `--allow-long-run` skips this check.
    pub fn check_run_length(&self) -> Result<()> {
        let (frames, steps) = self.run_length();
        let invalid = |key: &str, problem: String| Error::SceneInvalid {
            path: self.source.clone(),
            key: key.into(),
            problem,
        };
        let duration_key = if self.frames.is_some() {
            "--frames"
        } else {
            "time.duration"
        };
        if frames > MAX_FRAMES as f64 {
            return Err(invalid(
                duration_key,
                format!(
                    "gives {frames:.0} frames at time.frame_rate = {}, more than the {MAX_FRAMES} a run is allowed without --allow-long-run",
                    self.frame_rate
                ),
            ));
        }
        if steps > MAX_STEPS as f64 {
            return Err(invalid(
                "time.dt",
                format!(
                    "gives {steps:.3e} steps over the run ({} s of {} s steps), more than the {MAX_STEPS} a run is allowed without --allow-long-run",
                    (frames - 1.0) / self.frame_rate as f64,
                    self.dt
                ),
            ));
        }
        Ok(())
    }

    /// Steps from the start to output frame `frame`, rounded so that frame times follow
    /// `frame / frame_rate` without drift.
    pub fn steps_until_frame(&self, frame: u32) -> u64 {
        (frame as f64 / self.frame_rate as f64 / self.dt as f64).round() as u64
    }

    /// Overrides the image size (the CLI's `--size`).
    pub fn set_image_size(&mut self, width: u32, height: u32) -> Result<()> {
        for (side, value) in [("width", width), ("height", height)] {
            if !(1..=MAX_IMAGE_SIDE).contains(&value) {
                return Err(Error::InvalidOption {
                    option: "--size".into(),
                    problem: format!(
                        "the {side} must be between 1 and {MAX_IMAGE_SIDE} pixels, got {value}"
                    ),
                });
            }
        }
        self.camera.width = width;
        self.camera.height = height;
        Ok(())
    }

    /// Sets the duration so that exactly `frames` output frames are written (the CLI's
    /// `--frames`); a run made longer than the scene's has its moving solids' paths checked
    /// over the longer one.
    pub fn set_frame_count(&mut self, frames: u32) -> Result<()> {
        if frames == 0 {
            return Err(Error::InvalidOption {
                option: "--frames".into(),
                problem: "must be at least 1".into(),
            });
        }
        let duration = (frames - 1) as f32 / self.frame_rate;
        if duration > self.duration {
            solid_paths::check_longer_run(self, duration as f64, frames)?;
        }
        self.duration = duration;
        self.frames = Some(frames);
        Ok(())
    }
}

#[cfg(test)]
mod tests;
