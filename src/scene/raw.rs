//! The scene file's TOML schema as parsed, before validation (`validate.rs`).

use serde::Deserialize;

use super::effects::{
    BoundaryMethod, Damping, GradientCorrection, Gravity, PressureModel, SurfaceTension, Viscosity,
};
use super::{AdaptiveTimeStep, GradientNormalisation, Outputs, SmoothingKernel};

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    /// Names the output folder (out/NAME): letters, digits, `_` or `-`. Default: the file's stem.
    pub(super) name: Option<String>,
    /// The tank: an axis-aligned box whose faces are walls (or periodic).
    pub(super) domain: RawDomain,
    /// The particle lattice and the smoothing kernel.
    pub(super) particles: RawParticles,
    /// Blocks of fluid at rest or moving; at least one, none overlapping another.
    #[serde(rename = "fluid")]
    pub(super) fluids: Vec<RawFluid>,
    /// Boxes inside the domain (need a boundary made of particles), static or lifted.
    #[serde(rename = "obstacle", default)]
    pub(super) obstacles: Vec<RawObstacle>,
    /// Walls from closed triangle meshes (need a boundary of lattice particles).
    #[serde(rename = "solid", default)]
    pub(super) solids: Vec<super::solid::RawSolid>,
    /// Absorbing ends: velocities relaxed towards zero past a plane (Altomare et al. 2017).
    #[serde(rename = "damping_zone", default)]
    pub(super) damping_zones: Vec<super::damping_zone::RawDampingZone>,
    /// The fluid.
    pub(super) material: RawMaterial,
    // Effect tables are typed in a second step, so errors can name the method; the schema
    // (docs/scene-reference.md) describes them by their typed form.
    /// The equation of state, or DFSPH's pressure solve (required).
    #[schemars(with = "PressureModel")]
    pub(super) pressure: Option<toml::Value>,
    #[schemars(with = "Option<Viscosity>")]
    pub(super) viscosity: Option<toml::Value>,
    #[schemars(with = "Option<SurfaceTension>")]
    pub(super) surface_tension: Option<toml::Value>,
    #[schemars(with = "Option<Gravity>")]
    pub(super) gravity: Option<toml::Value>,
    #[schemars(with = "Option<Damping>")]
    pub(super) damping: Option<toml::Value>,
    #[schemars(with = "Option<GradientCorrection>")]
    pub(super) gradient_correction: Option<toml::Value>,
    /// How the fluid meets the domain's walls and the obstacles (required).
    #[schemars(with = "BoundaryMethod")]
    pub(super) boundary: Option<toml::Value>,
    /// The step, the duration and the output frames.
    pub(super) time: RawTime,
    /// Where the rendered frames look from.
    pub(super) camera: RawCamera,
    /// How the frames are drawn.
    #[serde(default)]
    pub(super) render: RawRender,
    /// Which files a run writes into out/NAME.
    #[serde(default)]
    pub(super) output: Outputs,
    /// Points, wave gauges and obstacle forces sampled on the GPU into probes.csv.
    pub(super) probes: Option<super::probes::RawProbes>,
    /// The surface mesh of each frame (with `[output] surface = true`).
    pub(super) surface: Option<super::SurfaceSettings>,
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDomain {
    /// The tank's lowest corner, m (y is up).
    pub(super) min: [f32; 3],
    /// The tank's highest corner, m; its faces are the walls.
    pub(super) max: [f32; 3],
    /// Axes along which the domain wraps around ("x", "y", "z"): no walls there.
    #[serde(default)]
    pub(super) periodic: Vec<String>,
    /// Whether the domain's faces are walls (default true); false: the domain is only the
    /// extent of the grid, `[[solid]]` meshes hold the fluid, and a particle that leaves the
    /// domain is removed (counted per frame and in the run's summary, and in no output after).
    #[serde(default = "yes")]
    pub(super) walls: bool,
}

fn yes() -> bool {
    true
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBox {
    pub(super) min: [f32; 3],
    pub(super) max: [f32; 3],
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObstacle {
    /// The box's lowest corner, m.
    pub(super) min: [f32; 3],
    /// The box's highest corner, m.
    pub(super) max: [f32; 3],
    /// m/s: the box rises out of the flow at this speed from t = 0 (a gate lifted at the
    /// release); absent or 0: static.
    #[schemars(range(min = 0))]
    pub(super) lift_speed: Option<f32>,
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawParticles {
    /// The lattice spacing of the initial particles, m: it sets the particle count and the resolution.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) spacing: f32,
    /// Kernel radius h in metres; give this or `kernel_radius_factor`, not both.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) kernel_radius: Option<f32>,
    /// Kernel radius as a multiple of the spacing.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) kernel_radius_factor: Option<f32>,
    /// "muller" (default) or "wendland".
    #[serde(default)]
    pub(super) kernel: SmoothingKernel,
    /// "kernel" (default) or "lattice".
    #[serde(default)]
    pub(super) gradient: GradientNormalisation,
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFluid {
    /// The block's lowest corner, m: particles fill it on a cubic lattice of `particles.spacing`.
    pub(super) min: Option<[f32; 3]>,
    /// The block's highest corner, m.
    pub(super) max: Option<[f32; 3]>,
    /// Instead of a box, a closed mesh to fill, OBJ (`.obj`) or STL (`.stl`), relative to the
    /// scene file: particles stand on the domain's lattice inside it.
    pub(super) mesh: Option<String>,
    /// Scales the mesh about its origin: one factor, or one per axis.
    #[schemars(with = "Option<serde_json::Value>")]
    pub(super) scale: Option<super::solid::Scale>,
    /// Turns the scaled mesh about its origin: `[x, y, z]` Euler angles in degrees (about x,
    /// then y, then z), or `{ axis = [x, y, z], degrees = a }`.
    #[schemars(with = "Option<serde_json::Value>")]
    pub(super) rotate: Option<super::solid::Rotation>,
    /// Moves the turned mesh, m.
    pub(super) translate: Option<[f32; 3]>,
    /// The block's initial velocity, m/s.
    #[serde(default)]
    pub(super) velocity: [f32; 3],
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    /// rho0, kg/m^3 (water: 1000); the particle mass follows from it and the spacing.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) rest_density: f32,
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTime {
    /// The time step, s; with `[time.adaptive]`, the largest step. At most one frame.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) dt: f32,
    /// Simulated seconds; frames = duration x frame_rate + 1 (the initial state is frame 0).
    #[schemars(range(min = 0))]
    pub(super) duration: f32,
    /// Output frames per simulated second.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) frame_rate: f32,
    /// The step follows the CFL condition, with `time.dt` as its largest size.
    pub(super) adaptive: Option<AdaptiveTimeStep>,
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    /// The eye, m.
    pub(super) position: [f32; 3],
    /// The point looked at, m.
    pub(super) target: [f32; 3],
    /// The image's up direction; not parallel to the view.
    #[serde(default = "default_up")]
    pub(super) up: [f32; 3],
    /// Vertical field of view, degrees.
    #[serde(default = "default_fov")]
    #[schemars(extend("exclusiveMinimum" = 1, "exclusiveMaximum" = 179))]
    pub(super) fov_degrees: f32,
    /// Image width, pixels (`wgsph run --size` overrides it).
    #[serde(default = "default_width")]
    #[schemars(range(min = 1, max = super::MAX_IMAGE_SIDE))]
    pub(super) width: u32,
    /// Image height, pixels.
    #[serde(default = "default_height")]
    #[schemars(range(min = 1, max = super::MAX_IMAGE_SIDE))]
    pub(super) height: u32,
    /// Key frames of a camera path.
    #[serde(rename = "key", default)]
    pub(super) keys: Vec<super::camera_moves::RawKey>,
    /// A turn around the target.
    pub(super) orbit: Option<super::camera_moves::RawOrbit>,
}

#[derive(Debug, Clone, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRender {
    /// Red, green, blue, each 0 to 1. Default: the paper's grey.
    pub(super) background: Option<[f32; 3]>,
    /// Pressure shown darkest; defaults to rho0 * |g| * fluid height.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) pressure_max: Option<f32>,
    /// Speed shown lightest; defaults to sqrt(2 |g| fluid height).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) speed_max: Option<f32>,
    /// Sphere radius as a multiple of the spacing.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) radius_factor: Option<f32>,
    /// What the colours show (default `paper`).
    #[schemars(with = "Option<super::ColourBy>")]
    pub(super) colour_by: Option<String>,
    /// The field's range [low, high] for a single-field colour map.
    pub(super) range: Option<[f32; 2]>,
    /// Draw a colour bar for single-field colour maps (default: with them).
    pub(super) colour_bar: Option<bool>,
    /// How the fluid is drawn (default `particles`).
    #[schemars(with = "Option<super::RenderStyle>")]
    pub(super) style: Option<String>,
    /// Draw the tank's floor and far walls (default: with the surface style).
    pub(super) tank: Option<bool>,
    /// Tint the surface style's water by colour_by (default false).
    pub(super) tint: Option<bool>,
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
