//! One module per GPU pass, each beside `shaders/<name>.wgsl`. A pass holds its kernel and the
//! bind group that ties it to `SimData`; `record` appends its dispatch to an encoder.

pub mod density;
pub mod dfsph_check;
pub mod dfsph_correct;
pub mod dfsph_factor;
pub mod dfsph_predict;
pub mod dfsph_source;
pub mod dfsph_warm_start;
pub mod forces;
pub mod gradient_correction;
pub mod grid_count;
pub mod integrate;
pub mod reorder;
pub mod scan;
pub mod sort_cells;
pub mod step_stats;
pub mod surface_normals;
pub mod time_step;
pub mod wall_pressure;
pub mod watchdog;

use crate::gpu::COMMON_WGSL;

/// A pass's source with the shared SPH code in front.
pub(crate) fn sph_source(pass: &str) -> String {
    format!("{COMMON_WGSL}\n{pass}")
}

/// A reducing pass's source: shared SPH code, the workgroup max reduction, then the pass.
pub(crate) fn reduce_source(pass: &str) -> String {
    format!(
        "{COMMON_WGSL}\n{}\n{pass}",
        include_str!("../../../shaders/reduce_max.wgsl")
    )
}

/// Grid neighbour lookup, for the passes that sum over neighbours.
const NEIGHBOURS_WGSL: &str = include_str!("../../../shaders/neighbours.wgsl");

/// A neighbour-summing pass's source: shared SPH code, the scene's smoothing kernel (`KERNEL`)
/// and periodic axes (`PERIODIC`, so a scene without them compiles no wrapping) as constants,
/// the kernels, grid lookup, then the pass.
pub(crate) fn neighbour_source(pass: &str, spec: crate::sim::params::Specialisation) -> String {
    let [x, y, z] = spec.periodic;
    format!(
        "{COMMON_WGSL}\nconst KERNEL: u32 = {}u;\nconst PERIODIC = vec3<bool>({x}, {y}, {z});\n{}\n{NEIGHBOURS_WGSL}\n{pass}",
        spec.kernel.shader_id(),
        include_str!("../../../shaders/kernels.wgsl")
    )
}

/// A pass that also sums over the boundary: with boundary particles it gets their lookup and
/// bindings 6-8 (and for dummy-particle walls the wall state at 15), otherwise functions that
/// add nothing.
pub(crate) fn boundary_source(pass: &str, spec: crate::sim::params::Specialisation) -> String {
    let boundary = if spec.boundary_particles {
        let wall_state = if spec.wall_pressure {
            include_str!("../../../shaders/boundary_wall_state.wgsl")
        } else {
            include_str!("../../../shaders/boundary_wall_mirror.wgsl")
        };
        format!(
            "const WALL_PRESSURE: bool = {};\nconst WALL_VISCOSITY: u32 = {}u;\n{wall_state}\n{}",
            spec.wall_pressure,
            if spec.no_slip { spec.viscosity } else { 0 },
            include_str!("../../../shaders/boundary_particles.wgsl")
        )
    } else {
        include_str!("../../../shaders/boundary_none.wgsl").to_string()
    };
    neighbour_source(&format!("{boundary}\n{pass}"), spec)
}

/// The corrected pressure gradient of a pass that applies pressure: the correction matrices
/// (binding 13) with `[gradient_correction]` (`Specialisation::gradient_correction`),
/// otherwise the plain gradient.
pub(crate) fn correction_wgsl(gradient_correction: u32) -> String {
    match gradient_correction {
        0 => include_str!("../../../shaders/gradient_correction_none.wgsl").to_string(),
        form => format!(
            "const SYMMETRIC_CORRECTION: bool = {};\n{}",
            form == 2,
            include_str!("../../../shaders/gradient_correction_binding.wgsl")
        ),
    }
}

/// The gradient correction matrices (binding 13), when the scene corrects.
pub(crate) fn correction_binding(
    data: &crate::sim::data::SimData,
) -> Option<(u32, crate::gpu::Binding, &wgpu::Buffer)> {
    data.correction
        .as_ref()
        .map(|c| (13, crate::gpu::Binding::StorageRead, c))
}

/// The forces pass's source: as `boundary_source`, plus the surface tension pair term (or one
/// that adds nothing) and the pressure gradient's correction (or none).
pub(crate) fn forces_source(pass: &str, spec: crate::sim::params::Specialisation) -> String {
    let tension = if spec.surface_tension {
        include_str!("../../../shaders/surface_tension.wgsl")
    } else {
        include_str!("../../../shaders/surface_tension_none.wgsl")
    };
    format!(
        "{tension}\n{}\n{}",
        correction_wgsl(spec.gradient_correction),
        boundary_source(pass, spec)
    )
}

/// The boundary particles' bindings (6: cell start, 7: cell count, 8: samples), when present.
pub(crate) fn boundary_bindings(
    data: &crate::sim::data::SimData,
) -> Vec<(u32, crate::gpu::Binding, &wgpu::Buffer)> {
    use crate::gpu::Binding::StorageRead;
    match &data.boundary {
        Some(b) => vec![
            (6, StorageRead, &b.cell_start),
            (7, StorageRead, &b.cell_count),
            (8, StorageRead, &b.samples),
        ],
        None => vec![],
    }
}

/// What every neighbour-loop pass binds: the parameters (0), the sorted particles (1, with
/// `particles` access), the grid's cell starts and counts (2, 3) and the boundary samples.
pub(crate) fn neighbour_bindings(
    data: &crate::sim::data::SimData,
    particles: crate::gpu::Binding,
) -> Vec<(u32, crate::gpu::Binding, &wgpu::Buffer)> {
    use crate::gpu::Binding::{StorageRead, Uniform};
    let mut entries = vec![
        (0, Uniform, &data.params),
        (1, particles, &data.sorted),
        (2, StorageRead, &data.cell_start),
        (3, StorageRead, &data.cell_count),
    ];
    entries.extend(boundary_bindings(data));
    entries
}

/// The clock's step for adaptive runs (binding 4), or the scene's fixed step.
pub(crate) fn clock_wgsl(adaptive: bool) -> &'static str {
    if adaptive {
        include_str!("../../../shaders/clock_binding.wgsl")
    } else {
        include_str!("../../../shaders/clock_none.wgsl")
    }
}

/// A DFSPH pass's source: shared SPH code, grid lookup, the boundary's terms, the clock, the
/// solver's shared code (dfsph_common.wgsl), then the pass.
pub(crate) fn dfsph_shader(pass: &str, spec: crate::sim::params::Specialisation) -> String {
    format!(
        "{}\n{}\n{}\n{}",
        clock_wgsl(spec.adaptive),
        correction_wgsl(spec.gradient_correction),
        include_str!("../../../shaders/dfsph_common.wgsl"),
        boundary_source(pass, spec)
    )
}

/// A DFSPH pass that measures the velocities' compression (dfsph_rate.wgsl).
pub(crate) fn dfsph_rate_shader(pass: &str, spec: crate::sim::params::Specialisation) -> String {
    let rate = include_str!("../../../shaders/dfsph_rate.wgsl");
    dfsph_shader(&format!("{rate}\n{pass}"), spec)
}

/// The overridable constants of a DFSPH pass for one solve.
pub(crate) fn dfsph_constants(
    spec: crate::sim::params::Specialisation,
    solve: crate::sim::dfsph::Solve,
) -> Vec<(&'static str, f64)> {
    vec![
        ("SOLVE", solve as u32 as f64),
        ("WALL_DENSITY", spec.wall_density as u32 as f64),
    ]
}

/// One kernel per DFSPH solve, indexed by `Solve as usize`.
pub(crate) struct PerSolve([crate::gpu::BoundKernel; 2]);

impl PerSolve {
    pub(crate) fn new(make: impl Fn(crate::sim::dfsph::Solve) -> crate::gpu::BoundKernel) -> Self {
        use crate::sim::dfsph::Solve;
        Self([make(Solve::Divergence), make(Solve::Density)])
    }

    /// Records `solve`'s kernel as an indirect dispatch (the counts dfsph_check writes).
    pub(crate) fn record_in(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        solve: crate::sim::dfsph::Solve,
        args: &wgpu::Buffer,
    ) {
        self.0[solve as usize].dispatch_indirect_in(pass, args);
    }
}
