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
//! A pass's module binds what its composed source declares; `tests/shaders.rs` parses and
//! validates every composition with naga, without a GPU.

use crate::sim::params::Specialisation;
use crate::sim::passes::slots;

macro_rules! wgsl {
    ($path:literal) => {
        include_str!(concat!("../../../shaders/", $path))
    };
}

/// Structs and helpers every pass shares.
pub const COMMON: &str = wgsl!("lib/common.wgsl");

/// The binding registry's slot numbers and the shared structs and helpers: what every compute
/// shader starts with.
fn common() -> String {
    format!("{}\n{COMMON}", slots::wgsl_constants())
}

/// A pass's source with the shared code in front.
fn with_common(pass: &str) -> String {
    format!("{}\n{pass}", common())
}

/// A reducing pass's source: shared code, the workgroup max reduction, then the pass.
fn with_reduction(pass: &str) -> String {
    format!("{}\n{}\n{pass}", common(), wgsl!("lib/reduce_max.wgsl"))
}

/// The periodic axes as a constant, so a scene without them compiles no wrapping.
fn periodic_constant(spec: Specialisation) -> String {
    let [x, y, z] = spec.periodic;
    format!("const PERIODIC = vec3<bool>({x}, {y}, {z});")
}

/// A neighbour-summing pass's source: shared code, the smoothing kernel (`KERNEL`) and periodic
/// axes as constants, the kernels, the grid's neighbour search, then the pass.
pub fn with_neighbours(pass: &str, spec: Specialisation) -> String {
    format!(
        "{}\nconst KERNEL: u32 = {}u;\n{}\n{}\n{}\n{}\n{pass}",
        common(),
        spec.kernel.shader_id(),
        periodic_constant(spec),
        wgsl!("lib/kernels.wgsl"),
        wgsl!("lib/neighbours.wgsl"),
        neighbour_textures(),
    )
}

/// A pass that also sums over the boundary: with boundary particles their lookup and bindings
/// 6-8 (for dummy-particle walls also the wall state at 15), otherwise functions that add
/// nothing.
fn with_boundary(pass: &str, spec: Specialisation) -> String {
    let boundary = if spec.boundary_particles {
        let wall_state = if spec.wall_pressure {
            wgsl!("variants/boundary_wall_state.wgsl")
        } else {
            wgsl!("variants/boundary_wall_mirror.wgsl")
        };
        let lift = if spec.lifted_obstacles {
            wgsl!("variants/boundary_lift.wgsl")
        } else {
            wgsl!("variants/boundary_lift_none.wgsl")
        };
        format!(
            "const WALL_PRESSURE: bool = {};\nconst WALL_VISCOSITY: u32 = {}u;\n{wall_state}\n{lift}\n{}",
            spec.wall_pressure,
            if spec.no_slip { spec.viscosity } else { 0 },
            wgsl!("variants/boundary_particles.wgsl")
        )
    } else {
        wgsl!("variants/boundary_none.wgsl").to_string()
    };
    with_neighbours(
        &format!("{}\n{boundary}\n{pass}", wgsl!("lib/boundary.wgsl")),
        spec,
    )
}

/// The corrected pressure gradient (the matrices at binding 13) or the plain one.
fn gradient_correction_variant(spec: Specialisation) -> String {
    match spec.gradient_correction {
        0 => wgsl!("variants/gradient_correction_none.wgsl").to_string(),
        form => format!(
            "const SYMMETRIC_CORRECTION: bool = {};\n{}",
            form == 2,
            wgsl!("variants/gradient_correction_binding.wgsl")
        ),
    }
}

/// The clock's step for adaptive runs (binding 4), or the scene's fixed step.
fn clock_variant(spec: Specialisation) -> &'static str {
    if spec.adaptive {
        wgsl!("variants/clock_binding.wgsl")
    } else {
        wgsl!("variants/clock_none.wgsl")
    }
}

/// A DFSPH pass's source: the clock, the gradient correction, the solver's shared code, the
/// boundary's terms, then the pass.
fn dfsph(pass: &str, spec: Specialisation) -> String {
    format!(
        "{}\n{}\n{}\n{}",
        clock_variant(spec),
        gradient_correction_variant(spec),
        wgsl!("lib/dfsph_common.wgsl"),
        with_boundary(pass, spec)
    )
}

/// A DFSPH pass that measures the velocities' compression.
fn dfsph_with_rate(pass: &str, spec: Specialisation) -> String {
    dfsph_with_static_cache(&format!("{}\n{pass}", wgsl!("lib/dfsph_rate.wgsl")), spec)
}

/// A DFSPH pass of the solves' iterations, which read the static boundary gradients
/// dfsph_factor kept and the step's neighbour list.
fn dfsph_with_static_cache(pass: &str, spec: Specialisation) -> String {
    dfsph(
        &with_step_neighbours(&with_neighbour_positions(&format!(
            "{}\n{pass}",
            wgsl!("lib/dfsph_static_cache.wgsl")
        ))),
        spec,
    )
}

pub fn grid_count() -> String {
    format!(
        "{}\n{}\n{}",
        common(),
        wgsl!("lib/cell_count.wgsl"),
        wgsl!("passes/grid_count.wgsl")
    )
}

/// The prefix sum's passes bind by slot but share no structs with the particle passes, only
/// `lib/scan.wgsl` with one another.
fn scan_pass(pass: &str) -> String {
    format!(
        "{}\n{}\n{pass}",
        slots::wgsl_constants(),
        wgsl!("lib/scan.wgsl")
    )
}

pub fn scan_blocks() -> String {
    scan_pass(wgsl!("passes/scan_blocks.wgsl"))
}

pub fn scan_single() -> String {
    scan_pass(wgsl!("passes/scan_single.wgsl"))
}

pub fn scan_add() -> String {
    scan_pass(wgsl!("passes/scan_add.wgsl"))
}

pub fn reorder() -> String {
    with_common(wgsl!("passes/reorder.wgsl"))
}

pub fn sort_cells() -> String {
    filling_neighbour_textures(wgsl!("passes/sort_cells.wgsl"))
}

/// The neighbour textures' texel lookup, with their width as a constant.
fn neighbour_textures() -> String {
    format!(
        "const NEIGHBOUR_TEXTURE_WIDTH: u32 = {}u;\n{}",
        crate::sim::layout::NEIGHBOUR_TEXTURE_WIDTH,
        wgsl!("lib/neighbour_textures.wgsl")
    )
}

/// A pass that fills the neighbour textures after the sort (`sort_cells`, or this one where the
/// cells are not ordered): the shared code and the texel lookup.
fn filling_neighbour_textures(pass: &str) -> String {
    format!("{}\n{}\n{pass}", common(), neighbour_textures())
}

pub fn neighbour_textures_pass() -> String {
    filling_neighbour_textures(wgsl!("passes/neighbour_textures.wgsl"))
}

/// Density, its lanes walking the grid per particle or, with `shared_walk` lanes a workgroup,
/// together (`DensityWalk`).
pub fn density(spec: Specialisation, shared_walk: Option<u32>) -> String {
    with_boundary(
        &format!(
            "const SHARED_WALK: bool = {};\nconst DENSITY_GROUP: u32 = {}u;\n{}\n{}\n{}",
            shared_walk.is_some(),
            shared_walk.unwrap_or(crate::gpu::WORKGROUP_SIZE),
            step_neighbour_capacity(),
            wgsl!("lib/eos.wgsl"),
            with_neighbour_positions(wgsl!("passes/density.wgsl"))
        ),
        spec,
    )
}

pub fn gradient_correction(spec: Specialisation) -> String {
    with_boundary(
        &with_neighbour_densities(wgsl!("passes/gradient_correction.wgsl")),
        spec,
    )
}

pub fn wall_pressure(spec: Specialisation) -> String {
    with_neighbours(
        &format!(
            "const NO_SLIP: bool = {};\nconst CONSERVATIVE: bool = {};\n{}\n{}",
            spec.no_slip,
            spec.conservative_walls,
            wgsl!("lib/eos.wgsl"),
            with_neighbour_densities(wgsl!("passes/wall_pressure.wgsl"))
        ),
        spec,
    )
}

pub fn surface_normals(spec: Specialisation) -> String {
    with_neighbours(
        &with_neighbour_densities(wgsl!("passes/surface_normals.wgsl")),
        spec,
    )
}

/// Forces: the boundary's terms, surface tension's pair term (or one that adds nothing) and the
/// pressure gradient's correction (or none).
pub fn forces(spec: Specialisation) -> String {
    let tension = if spec.surface_tension {
        wgsl!("variants/surface_tension.wgsl")
    } else {
        wgsl!("variants/surface_tension_none.wgsl")
    };
    let step_stats = if spec.adaptive {
        wgsl!("variants/step_stats_max.wgsl")
    } else {
        wgsl!("variants/step_stats_none.wgsl")
    };
    format!(
        "{tension}\n{step_stats}\n{}\n{}",
        gradient_correction_variant(spec),
        with_boundary(
            &with_step_neighbours(&with_neighbour_densities(wgsl!("passes/forces.wgsl"))),
            spec,
        )
    )
}

/// The list's capacity, shared by density (which writes the list) and its readers.
fn step_neighbour_capacity() -> String {
    format!(
        "const STEP_NEIGHBOUR_CAPACITY: u32 = {}u;",
        crate::sim::layout::STEP_NEIGHBOUR_CAPACITY
    )
}

/// A pass that gathers the sorted positions from their texture (`lib/neighbour_positions.wgsl`).
fn with_neighbour_positions(pass: &str) -> String {
    format!("{}\n{pass}", wgsl!("lib/neighbour_positions.wgsl"))
}

/// A pass after density that gathers the positions and density's (density, pressure) texture
/// (`lib/neighbour_densities.wgsl`).
fn with_neighbour_densities(pass: &str) -> String {
    with_neighbour_positions(&format!(
        "{}\n{pass}",
        wgsl!("lib/neighbour_densities.wgsl")
    ))
}

/// A pass after density that reads the step's neighbour list (composed after the grid walk).
fn with_step_neighbours(pass: &str) -> String {
    format!(
        "{}\n{}\n{pass}",
        step_neighbour_capacity(),
        wgsl!("lib/step_neighbours.wgsl")
    )
}

pub fn time_step() -> String {
    with_common(wgsl!("passes/time_step.wgsl"))
}

/// Integrate: the clock (adaptive runs), the walls' face contact, the obstacles' contact and
/// guard (scenes with obstacles) and the next step's cell counts (the grid search) bound only
/// where used.
pub fn integrate(spec: Specialisation, counts_cells: bool) -> String {
    let obstacles = if spec.obstacles {
        wgsl!("variants/obstacles_guard.wgsl")
    } else {
        wgsl!("variants/obstacles_none.wgsl")
    };
    let count = if counts_cells {
        wgsl!("lib/cell_count.wgsl")
    } else {
        wgsl!("variants/integrate_count_none.wgsl")
    };
    format!(
        "{}\n{}\n{}\n{}\n{obstacles}\n{count}\n{}",
        common(),
        periodic_constant(spec),
        clock_variant(spec),
        wgsl!("lib/face_contact.wgsl"),
        wgsl!("passes/integrate.wgsl")
    )
}

pub fn watchdog() -> String {
    with_reduction(wgsl!("passes/watchdog.wgsl"))
}

pub fn dfsph_factor(spec: Specialisation) -> String {
    let walls = if spec.dfsph_walls {
        wgsl!("variants/dfsph_walls_list.wgsl")
    } else {
        wgsl!("variants/dfsph_walls_list_none.wgsl")
    };
    dfsph(
        &with_step_neighbours(&with_neighbour_positions(&format!(
            "{walls}\n{}",
            wgsl!("passes/dfsph_factor.wgsl")
        ))),
        spec,
    )
}

pub fn dfsph_warm_start(spec: Specialisation) -> String {
    dfsph(wgsl!("passes/dfsph_warm_start.wgsl"), spec)
}

pub fn dfsph_source(spec: Specialisation) -> String {
    dfsph_with_rate(
        &format!(
            "{}\n{}",
            wgsl!("lib/dfsph_residual.wgsl"),
            wgsl!("passes/dfsph_source.wgsl")
        ),
        spec,
    )
}

pub fn dfsph_correct(spec: Specialisation) -> String {
    let walls = if spec.dfsph_walls {
        wgsl!("variants/dfsph_walls_push.wgsl")
    } else {
        wgsl!("variants/dfsph_walls_none.wgsl")
    };
    dfsph_with_static_cache(
        &format!("{walls}\n{}", wgsl!("passes/dfsph_correct.wgsl")),
        spec,
    )
}

/// The walls' own pass, which only boundary samples have (so it composes with them whatever
/// `spec` says).
pub fn dfsph_walls(spec: Specialisation) -> String {
    let spec = Specialisation {
        boundary_particles: true,
        ..spec
    };
    dfsph(
        &format!(
            "{}\n{}\n{}",
            step_neighbour_capacity(),
            wgsl!("lib/dfsph_residual.wgsl"),
            with_neighbour_positions(wgsl!("passes/dfsph_walls.wgsl"))
        ),
        spec,
    )
}

pub fn dfsph_check(spec: Specialisation) -> String {
    dfsph(wgsl!("passes/dfsph_check.wgsl"), spec)
}

pub fn dfsph_predict(spec: Specialisation) -> String {
    dfsph(wgsl!("passes/dfsph_predict.wgsl"), spec)
}

/// Probes: the clock (adaptive runs), the gradient correction and the boundary's pair terms,
/// as forces sees them, and the walls' face contact, as integrate applies it.
pub fn probes(spec: Specialisation) -> String {
    // Without boundary particles no force probe exists, but the pass still compiles its arm.
    let no_walls = if spec.boundary_particles {
        ""
    } else {
        "const WALL_PRESSURE: bool = false;"
    };
    format!(
        "const ADAPTIVE: bool = {};\n{no_walls}\n{}\n{}\n{}",
        spec.adaptive,
        clock_variant(spec),
        gradient_correction_variant(spec),
        with_boundary(
            &format!(
                "{}\n{}",
                wgsl!("lib/face_contact.wgsl"),
                wgsl!("passes/probes.wgsl")
            ),
            spec
        )
    )
}

/// The diagnostic neighbour-list kernel (`Simulation::neighbour_lists`).
pub fn neighbour_list(spec: Specialisation) -> String {
    with_neighbours(wgsl!("debug/neighbour_list.wgsl"), spec)
}

/// The renderer's impostor shader (vertex and fragment).
pub fn impostor() -> &'static str {
    wgsl!("render/impostor.wgsl")
}

/// The surface style's passes, on the impostors' vertex stage.
pub fn surface() -> String {
    format!(
        "{}\n{}",
        wgsl!("render/impostor.wgsl"),
        wgsl!("render/surface.wgsl")
    )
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
