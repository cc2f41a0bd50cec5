//! The shader composer: every compute shader of the step as one function of the scene's
//! `Specialisation`, from the four folders of `shaders/`:
//!
//! - `lib/`: code shared by many passes (structs and helpers, kernels, the neighbour search,
//!   the equation of state, the workgroup reduction, DFSPH's shared code);
//! - `passes/`: one entry point per pass, named as its Rust module;
//! - `variants/`: pairs that give one function or binding two ways, chosen by an effect (the
//!   boundary's, the clock's, the obstacles', surface tension's, the gradient correction's);
//! - `render/` and `debug/`: the renderer's impostors and the diagnostic neighbour list.
//!
//! A file names what it uses at its top, one `#import NAME` a line: a path (`lib/kernels`) is
//! that file, a bare name (`boundary`, `clock`, `kernel`) is a choice this composer makes from
//! the specialisation (`Choices`): a variant file, or constants it writes. Each file comes in
//! once, after what it imports (WGSL declarations may come in any order). A pass's module binds
//! what its composed source uses; `tests/shaders.rs` parses and validates every composition
//! with naga, without a GPU.

use crate::sim::params::Specialisation;
use crate::sim::passes::slots;
use crate::sim::registry::REGISTERED;

macro_rules! wgsl {
    ($path:literal) => {
        include_str!(concat!("../../../shaders/", $path))
    };
}

/// `(path, text)` of `shaders/<path>.wgsl`, as `FILES` lists it.
macro_rules! wgsl_file {
    ($path:literal) => {
        (
            $path,
            include_str!(concat!("../../../shaders/", $path, ".wgsl")),
        )
    };
}

/// Every file an `#import` may name, by its path in `shaders/` without `.wgsl`.
const FILES: &[(&str, &str)] = &[
    wgsl_file!("lib/boundary"),
    wgsl_file!("lib/cell_count"),
    wgsl_file!("lib/common"),
    wgsl_file!("lib/dfsph_common"),
    wgsl_file!("lib/dfsph_rate"),
    wgsl_file!("lib/dfsph_residual"),
    wgsl_file!("lib/dfsph_static_cache"),
    wgsl_file!("lib/eos"),
    wgsl_file!("lib/face_contact"),
    wgsl_file!("lib/kernels"),
    wgsl_file!("lib/neighbour_densities"),
    wgsl_file!("lib/neighbour_positions"),
    wgsl_file!("lib/neighbour_textures"),
    wgsl_file!("lib/neighbours"),
    wgsl_file!("lib/reduce_max"),
    wgsl_file!("lib/scan"),
    wgsl_file!("lib/step_neighbours"),
    wgsl_file!("passes/density"),
    wgsl_file!("passes/dfsph_check"),
    wgsl_file!("passes/dfsph_correct"),
    wgsl_file!("passes/dfsph_factor"),
    wgsl_file!("passes/dfsph_predict"),
    wgsl_file!("passes/dfsph_source"),
    wgsl_file!("passes/dfsph_walls"),
    wgsl_file!("passes/dfsph_warm_start"),
    wgsl_file!("passes/forces"),
    wgsl_file!("passes/gradient_correction"),
    wgsl_file!("passes/grid_count"),
    wgsl_file!("passes/integrate"),
    wgsl_file!("passes/neighbour_textures"),
    wgsl_file!("passes/probes"),
    wgsl_file!("passes/reorder"),
    wgsl_file!("passes/scan_add"),
    wgsl_file!("passes/scan_blocks"),
    wgsl_file!("passes/scan_single"),
    wgsl_file!("passes/sort_cells"),
    wgsl_file!("passes/surface_normals"),
    wgsl_file!("passes/time_step"),
    wgsl_file!("passes/wall_pressure"),
    wgsl_file!("passes/watchdog"),
    wgsl_file!("variants/boundary_lift"),
    wgsl_file!("variants/boundary_lift_none"),
    wgsl_file!("variants/boundary_motion"),
    wgsl_file!("lib/solid_pose"),
    wgsl_file!("passes/solid_poses"),
    wgsl_file!("variants/boundary_motion_none"),
    wgsl_file!("variants/boundary_none"),
    wgsl_file!("variants/boundary_particles"),
    wgsl_file!("variants/boundary_wall_mirror"),
    wgsl_file!("variants/boundary_wall_state"),
    wgsl_file!("variants/clock_binding"),
    wgsl_file!("variants/clock_none"),
    wgsl_file!("variants/dfsph_walls_list"),
    wgsl_file!("variants/dfsph_walls_list_none"),
    wgsl_file!("variants/dfsph_walls_none"),
    wgsl_file!("variants/dfsph_walls_push"),
    wgsl_file!("variants/gradient_correction_binding"),
    wgsl_file!("variants/gradient_correction_none"),
    wgsl_file!("variants/integrate_count_none"),
    wgsl_file!("variants/obstacles_guard"),
    wgsl_file!("variants/obstacles_none"),
    wgsl_file!("variants/step_stats_max"),
    wgsl_file!("variants/step_stats_none"),
    wgsl_file!("variants/surface_tension"),
    wgsl_file!("variants/surface_tension_none"),
    wgsl_file!("debug/neighbour_list"),
];

/// The text of library file `path`: one of `FILES`, or a registered effect's variant.
fn file(path: &str) -> &'static str {
    let effects = REGISTERED
        .iter()
        .filter_map(|e| e.integrate_hook())
        .map(|hook| hook.file);
    FILES
        .iter()
        .copied()
        .chain(effects)
        .find(|(name, _)| *name == path)
        .map(|(_, text)| text)
        .unwrap_or_else(|| panic!("#import {path}: no such file in shaders/"))
}

/// What a bare `#import` name stands for in one composition.
enum Choice {
    /// A file of `shaders/`.
    File(&'static str),
    /// Text the composer writes (constants), which may `#import` in turn.
    Text(String),
}

/// The choices of one composition: the specialisation's, and a pass's own constants.
struct Choices(Vec<(&'static str, Choice)>);

impl Choices {
    fn with(mut self, name: &'static str, choice: Choice) -> Self {
        self.0.push((name, choice));
        self
    }

    /// The choices every composition has: the slot numbers and the buffers' shapes.
    fn plain() -> Self {
        use Choice::Text;
        Self(vec![
            ("slots", Text(slots::wgsl_constants())),
            ("particle_flags", Text(particle_flags())),
            (
                "neighbour_texture_width",
                Text(format!(
                    "const NEIGHBOUR_TEXTURE_WIDTH: u32 = {}u;",
                    crate::sim::layout::NEIGHBOUR_TEXTURE_WIDTH
                )),
            ),
            (
                "step_neighbour_capacity",
                Text(format!(
                    "const STEP_NEIGHBOUR_CAPACITY: u32 = {}u;",
                    crate::sim::layout::STEP_NEIGHBOUR_CAPACITY
                )),
            ),
            (
                "motion_limits",
                Text(format!(
                    "const MAX_MOVING_SOLIDS: u32 = {}u;\nconst MOTION_DIFFERENCE_STEP: f32 = {:?};",
                    crate::sim::moving::MAX_MOVING_SOLIDS,
                    crate::sim::moving::MOTION_DIFFERENCE_STEP as f32
                )),
            ),
        ])
    }

    /// Every choice the specialisation makes, and the plain ones.
    fn for_spec(spec: Specialisation) -> Self {
        use Choice::{File, Text};
        let variants = variant_points(spec);
        let [x, y, z] = spec.periodic;
        let wall_viscosity = if spec.no_slip { spec.viscosity } else { 0 };
        let mut choices = Self::plain();
        choices.0.extend([
            ("kernel", Text(format!("const KERNEL: u32 = {}u;", spec.kernel.shader_id()))),
            ("periodic", Text(format!("const PERIODIC = vec3<bool>({x}, {y}, {z});"))),
            (
                "domain_walls",
                Text(format!("const DOMAIN_WALLS: bool = {};", spec.domain_walls)),
            ),
            (
                "boundary_walls",
                Text(format!(
                    "const WALL_PRESSURE: bool = {};\nconst WALL_VISCOSITY: u32 = {wall_viscosity}u;",
                    spec.wall_pressure
                )),
            ),
            (
                "symmetric_correction",
                Text(format!(
                    "const SYMMETRIC_CORRECTION: bool = {};",
                    spec.gradient_correction == 2
                )),
            ),
        ]);
        choices
            .0
            .extend(variants.map(|(name, on, yes, no)| (name, File(if on { yes } else { no }))));
        choices
            .0
            .push(("registered_integrate", registered_integrate(spec)));
        choices
    }

    fn get(&self, name: &str) -> &Choice {
        self.0
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, choice)| choice)
            .unwrap_or_else(|| panic!("#import {name}: the composer makes no such choice"))
    }

    /// `entry` with everything it imports, each file once, in front of what imports it.
    fn compose(&self, entry: &str) -> String {
        let mut out = String::new();
        let mut seen: Vec<String> = Vec::new();
        self.include(entry, &mut seen, &mut out);
        out
    }

    fn include(&self, name: &str, seen: &mut Vec<String>, out: &mut String) {
        let (key, text) = if name.contains('/') {
            (name.to_string(), file(name).to_string())
        } else {
            match self.get(name) {
                Choice::File(path) => (path.to_string(), file(path).to_string()),
                Choice::Text(text) => (name.to_string(), text.clone()),
            }
        };
        if seen.contains(&key) {
            return;
        }
        seen.push(key);
        for line in text.lines() {
            if let Some(import) = line.strip_prefix("#import ") {
                self.include(import.trim(), seen, out);
            }
        }
        for line in text.lines().filter(|l| !l.starts_with("#import ")) {
            out.push_str(line);
            out.push('\n');
        }
    }
}

/// `#import registered_integrate`: the named effects' integrate hooks (`IntegrateHook`), each
/// file imported and its functions called in registration order.
fn registered_integrate(spec: Specialisation) -> Choice {
    let hooks: Vec<_> = REGISTERED
        .iter()
        .enumerate()
        .filter(|(i, _)| spec.effects.contains(*i))
        .filter_map(|(_, effect)| effect.integrate_hook())
        .collect();
    let imports: String = hooks
        .iter()
        .map(|h| format!("#import {}\n", h.file.0))
        .collect();
    let accelerations: String = hooks
        .iter()
        .filter_map(|h| h.acceleration)
        .map(|f| format!(" + {f}(x)"))
        .collect();
    let velocities: String = hooks
        .iter()
        .filter_map(|h| h.velocity)
        .map(|f| format!("    out = {f}(x, out, dt);\n"))
        .collect();
    let guards: String = hooks
        .iter()
        .filter_map(|h| h.guard)
        .map(|f| format!("    moved = {f}(x, v) || moved;\n"))
        .collect();
    Choice::Text(format!(
        "{imports}fn registered_acceleration(x: vec3<f32>) -> vec3<f32> {{\n    return vec3<f32>(0.0){accelerations};\n}}\n\n\
         fn registered_velocity(x: vec3<f32>, v: vec3<f32>, dt: f32) -> vec3<f32> {{\n    var out = v;\n{velocities}    return out;\n}}\n\n\
         fn registered_guard(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {{\n    var moved = false;\n{guards}    return moved;\n}}\n"
    ))
}

/// Each variant point of `spec`: the name files import, whether the effect is on, its two
/// files.
fn variant_points(spec: Specialisation) -> [(&'static str, bool, &'static str, &'static str); 11] {
    [
        (
            "boundary",
            spec.boundary_particles,
            "variants/boundary_particles",
            "variants/boundary_none",
        ),
        (
            "boundary_wall_state",
            spec.wall_pressure,
            "variants/boundary_wall_state",
            "variants/boundary_wall_mirror",
        ),
        (
            "boundary_lift",
            spec.lifted_obstacles,
            "variants/boundary_lift",
            "variants/boundary_lift_none",
        ),
        (
            "boundary_motion",
            spec.moving_solids,
            "variants/boundary_motion",
            "variants/boundary_motion_none",
        ),
        (
            "gradient_correction",
            spec.gradient_correction != 0,
            "variants/gradient_correction_binding",
            "variants/gradient_correction_none",
        ),
        (
            "clock",
            spec.adaptive,
            "variants/clock_binding",
            "variants/clock_none",
        ),
        (
            "surface_tension",
            spec.surface_tension,
            "variants/surface_tension",
            "variants/surface_tension_none",
        ),
        (
            "step_stats",
            spec.adaptive,
            "variants/step_stats_max",
            "variants/step_stats_none",
        ),
        (
            "obstacles",
            spec.obstacles,
            "variants/obstacles_guard",
            "variants/obstacles_none",
        ),
        (
            "dfsph_walls_list",
            spec.dfsph_walls,
            "variants/dfsph_walls_list",
            "variants/dfsph_walls_list_none",
        ),
        (
            "dfsph_walls_push",
            spec.dfsph_walls,
            "variants/dfsph_walls_push",
            "variants/dfsph_walls_none",
        ),
    ]
}

/// `passes/<pass>` (or another entry file) composed with `spec`'s choices.
fn pass(entry: &str, spec: Specialisation) -> String {
    Choices::for_spec(spec).compose(entry)
}

pub fn grid_count() -> String {
    Choices::plain().compose("passes/grid_count")
}

pub fn scan_blocks() -> String {
    Choices::plain().compose("passes/scan_blocks")
}

pub fn scan_single() -> String {
    Choices::plain().compose("passes/scan_single")
}

pub fn scan_add() -> String {
    Choices::plain().compose("passes/scan_add")
}

pub fn reorder() -> String {
    Choices::plain().compose("passes/reorder")
}

pub fn sort_cells() -> String {
    Choices::plain().compose("passes/sort_cells")
}

pub fn neighbour_textures_pass() -> String {
    Choices::plain().compose("passes/neighbour_textures")
}

/// Density, its lanes walking the grid per particle or, with `shared_walk` lanes a workgroup,
/// together (`DensityWalk`).
pub fn density(spec: Specialisation, shared_walk: Option<u32>) -> String {
    let walk = format!(
        "const SHARED_WALK: bool = {};\nconst DENSITY_GROUP: u32 = {}u;",
        shared_walk.is_some(),
        shared_walk.unwrap_or(crate::gpu::WORKGROUP_SIZE),
    );
    Choices::for_spec(spec)
        .with("density_walk", Choice::Text(walk))
        .compose("passes/density")
}

pub fn gradient_correction(spec: Specialisation) -> String {
    pass("passes/gradient_correction", spec)
}

pub fn wall_pressure(spec: Specialisation) -> String {
    let walls = format!(
        "const NO_SLIP: bool = {};\nconst CONSERVATIVE: bool = {};",
        spec.no_slip, spec.conservative_walls,
    );
    Choices::for_spec(spec)
        .with("wall_pressure_walls", Choice::Text(walls))
        .compose("passes/wall_pressure")
}

pub fn surface_normals(spec: Specialisation) -> String {
    pass("passes/surface_normals", spec)
}

pub fn forces(spec: Specialisation) -> String {
    pass("passes/forces", spec)
}

pub fn solid_poses(spec: Specialisation) -> String {
    pass("passes/solid_poses", spec)
}

pub fn time_step() -> String {
    Choices::plain().compose("passes/time_step")
}

/// Integrate, counting the next step's cells with the grid search (`counts_cells`).
pub fn integrate(spec: Specialisation, counts_cells: bool) -> String {
    let count = if counts_cells {
        "lib/cell_count"
    } else {
        "variants/integrate_count_none"
    };
    Choices::for_spec(spec)
        .with("cell_count", Choice::File(count))
        .compose("passes/integrate")
}

pub fn watchdog() -> String {
    Choices::plain().compose("passes/watchdog")
}

pub fn dfsph_factor(spec: Specialisation) -> String {
    pass("passes/dfsph_factor", spec)
}

pub fn dfsph_warm_start(spec: Specialisation) -> String {
    pass("passes/dfsph_warm_start", spec)
}

pub fn dfsph_source(spec: Specialisation) -> String {
    pass("passes/dfsph_source", spec)
}

pub fn dfsph_correct(spec: Specialisation) -> String {
    pass("passes/dfsph_correct", spec)
}

/// The walls' own pass, which only boundary samples have (so it composes with them whatever
/// `spec` says).
pub fn dfsph_walls(spec: Specialisation) -> String {
    let spec = Specialisation {
        boundary_particles: true,
        ..spec
    };
    pass("passes/dfsph_walls", spec)
}

pub fn dfsph_check(spec: Specialisation) -> String {
    pass("passes/dfsph_check", spec)
}

pub fn dfsph_predict(spec: Specialisation) -> String {
    pass("passes/dfsph_predict", spec)
}

/// Probes: the clock (adaptive runs), the gradient correction and the boundary's pair terms,
/// as forces sees them, and the walls' face contact, as integrate applies it.
pub fn probes(spec: Specialisation) -> String {
    // Without boundary particles no force probe exists, but the pass still compiles its arm.
    let no_walls = if spec.boundary_particles {
        ""
    } else {
        "\nconst WALL_PRESSURE: bool = false;"
    };
    let settings = format!("const ADAPTIVE: bool = {};{no_walls}", spec.adaptive);
    Choices::for_spec(spec)
        .with("probe_settings", Choice::Text(settings))
        .compose("passes/probes")
}

/// The diagnostic neighbour-list kernel (`Simulation::neighbour_lists`).
pub fn neighbour_list(spec: Specialisation) -> String {
    pass("debug/neighbour_list", spec)
}

/// The renderer's impostor shader (vertex and fragment).
pub fn impostor() -> String {
    format!("{}\n{}", particle_flags(), wgsl!("render/impostor.wgsl"))
}

/// The particle's flag bits as WGSL constants (`Particle::REMOVED`), for the passes and the
/// renderer alike.
fn particle_flags() -> String {
    format!(
        "const PARTICLE_REMOVED: u32 = {}u;",
        crate::sim::params::Particle::REMOVED
    )
}

/// The surface style's passes, on the impostors' vertex stage.
pub fn surface() -> String {
    format!("{}\n{}", impostor(), wgsl!("render/surface.wgsl"))
}

/// Every compute shader a step with `spec` can build, by pass name (DFSPH's passes and the
/// diagnostic kernel included), as composed.
pub fn every_compute_shader(spec: Specialisation) -> Vec<(&'static str, String)> {
    vec![
        ("grid_count", grid_count()),
        ("scan_blocks", scan_blocks()),
        ("scan_add", scan_add()),
        ("scan_single", scan_single()),
        ("reorder", reorder()),
        ("sort_cells", sort_cells()),
        ("neighbour_textures", neighbour_textures_pass()),
        ("density", density(spec, None)),
        ("density_shared_walk", density(spec, Some(8))),
        ("gradient_correction", gradient_correction(spec)),
        ("wall_pressure", wall_pressure(spec)),
        ("surface_normals", surface_normals(spec)),
        ("forces", forces(spec)),
        ("time_step", time_step()),
        ("solid_poses", solid_poses(spec)),
        ("integrate", integrate(spec, true)),
        ("integrate_all_pairs", integrate(spec, false)),
        ("watchdog", watchdog()),
        ("dfsph_factor", dfsph_factor(spec)),
        ("dfsph_warm_start", dfsph_warm_start(spec)),
        ("dfsph_source", dfsph_source(spec)),
        ("dfsph_correct", dfsph_correct(spec)),
        ("dfsph_walls", dfsph_walls(spec)),
        ("dfsph_check", dfsph_check(spec)),
        ("dfsph_predict", dfsph_predict(spec)),
        ("probes", probes(spec)),
        ("neighbour_list", neighbour_list(spec)),
    ]
}
