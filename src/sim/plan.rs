//! Scene -> plan: the ordered list of passes one time step runs, each with the effects it
//! applies, and the buffers the step needs. The simulation is built from the plan and records
//! exactly its passes, so the printed plan (`wgsph run SCENE --plan`, and every run log) is what
//! runs.
//!
//! The order is fixed: sort (grid_count, scan, reorder, sort_cells), density (with the pressure
//! model and the boundary's density term), forces (pressure force, then the viscosity method),
//! integrate (gravity, symplectic Euler, the boundary's collision response). An optional effect a
//! scene does not name appears in no pass: its code is compiled out through pipeline-overridable
//! constants (`Specialisation`), and it has no buffer.

use std::fmt;

use crate::scene::{BoundaryMethod, Scene, Viscosity};
use crate::sim::dfsph::Solve;
use crate::sim::layout::{scan_level_lengths, BufferLayout};
use crate::sim::params::{Grid, Specialisation};
use crate::sim::{CellOrder, NeighbourSearch};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassKind {
    GridCount,
    Scan,
    Reorder,
    SortCells,
    /// The all-pairs ablation has no sort: the state is copied as it is.
    CopyUnsorted,
    /// The sorted positions and velocities into the textures the neighbour loops read.
    NeighbourTextures,
    Density,
    /// `[gradient_correction]`: the correction matrices after density.
    GradientCorrection,
    /// Dummy-particle walls: each wall particle's pressure, density and velocity from the fluid
    /// around it, after density.
    WallPressure,
    SurfaceNormals,
    Forces,
    /// `[probes]`: one workgroup samples every probe when a sample is due.
    Probes,
    TimeStep,
    Integrate,
    /// DFSPH: alpha_i after the density.
    DfsphFactor,
    /// DFSPH: the divergence-free solve (warm start, then iterations to its tolerance).
    DivergenceSolve,
    /// DFSPH: the non-pressure forces and gravity advance the velocity.
    DfsphPredict,
    /// DFSPH: the constant-density solve.
    DensitySolve,
}

impl PassKind {
    /// The pass's name: its shader file, Rust module and wgpu label.
    pub fn name(self) -> &'static str {
        match self {
            PassKind::GridCount => "grid_count",
            PassKind::Scan => "scan",
            PassKind::Reorder => "reorder",
            PassKind::SortCells => "sort_cells",
            PassKind::CopyUnsorted => "copy",
            PassKind::NeighbourTextures => "neighbour_textures",
            PassKind::Density => "density",
            PassKind::GradientCorrection => "gradient_correction",
            PassKind::WallPressure => "wall_pressure",
            PassKind::SurfaceNormals => "surface_normals",
            PassKind::Forces => "forces",
            PassKind::Probes => "probes",
            PassKind::TimeStep => "time_step",
            PassKind::Integrate => "integrate",
            PassKind::DfsphFactor => "dfsph_factor",
            PassKind::DivergenceSolve => "divergence_solve",
            PassKind::DfsphPredict => "dfsph_predict",
            PassKind::DensitySolve => "density_solve",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPass {
    pub kind: PassKind,
    /// "per particle", "per cell", ...
    pub over: &'static str,
    /// What the pass computes, one entry per effect or stage it applies.
    pub applies: Vec<String>,
}

/// What the plan says about the boundary beyond the scene's own numbers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoundaryInfo {
    /// The pseudo wall particle's strength (impulse boundary).
    pub wall_density_scale: f32,
    /// Boundary particles: how many samples, and the factor on Akinci's volumes.
    pub samples: usize,
    pub volume_scale: f32,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub scene: String,
    pub particles: u64,
    pub grid: Grid,
    pub search: NeighbourSearch,
    pub cell_order: CellOrder,
    pub specialisation: Specialisation,
    pub passes: Vec<PlannedPass>,
    pub buffers: BufferLayout,
}

fn pass(kind: PassKind, over: &'static str, applies: Vec<String>) -> PlannedPass {
    PlannedPass {
        kind,
        over,
        applies,
    }
}

/// What integrate's guard does, and where: it counts every particle it moves (the watchdog
/// reports them per frame), since with particle walls it should never act.
fn guard_description(scene: &Scene, place: &str) -> String {
    let mut text = format!("guard: clamp into the box {place} (counted)");
    if !scene.obstacles.is_empty() {
        text.push_str(&format!(
            ", and out of {} obstacle box(es)",
            scene.obstacles.len()
        ));
        let lifted: Vec<String> = scene
            .obstacle_lift_speeds
            .iter()
            .filter(|&&v| v > 0.0)
            .map(|v| format!("{v} m/s"))
            .collect();
        if !lifted.is_empty() {
            // The boundary's walks leave out what a lifted box has risen off (boundary_lift.wgsl).
            text.push_str(&format!(
                " ({} lifted from t = 0 at {}, their wall particles below the risen box left out of every boundary sum)",
                lifted.len(),
                lifted.join(", ")
            ));
        }
    }
    text
}

/// The sort's passes: count, scan, scatter and the in-cell order, or the all-pairs copy.
fn sort_passes(grid: Grid, search: NeighbourSearch, cell_order: CellOrder) -> Vec<PlannedPass> {
    const TEXTURES: &str =
        "positions and velocities into the textures the neighbour loops gather from";
    let mut passes = Vec::new();
    match search {
        NeighbourSearch::Grid => {
            let cells = grid.cell_count() as u32;
            let levels = scan_level_lengths(cells).len();
            passes.push(pass(
                PassKind::GridCount,
                "per particle",
                vec![match grid.cells_per_kernel_radius {
                    1 => "bin into cells one kernel radius wide (atomic count)".to_string(),
                    k => format!("bin into cells 1/{k} kernel radius wide (atomic count)"),
                }],
            ));
            passes.push(pass(
                PassKind::Scan,
                "per cell",
                vec![if crate::sim::layout::single_workgroup_scan(cells) {
                    "parallel exclusive prefix sum of the cell counts (one workgroup, a run of cells a lane)".to_string()
                } else {
                    format!(
                        "parallel exclusive prefix sum of the cell counts ({levels} level{})",
                        if levels == 1 { "" } else { "s" }
                    )
                }],
            ));
            passes.push(pass(
                PassKind::Reorder,
                "per particle",
                vec!["scatter into cell order".into()],
            ));
            if cell_order == CellOrder::ById {
                // The pass that orders a cell also writes its textures: a dispatch fewer.
                passes.push(pass(
                    PassKind::SortCells,
                    "per cell",
                    vec![
                        "order each cell by particle id (bit-reproducible runs)".into(),
                        TEXTURES.into(),
                    ],
                ));
                return passes;
            }
        }
        NeighbourSearch::AllPairs => passes.push(pass(
            PassKind::CopyUnsorted,
            "buffer copy",
            vec!["no sort: every particle against every other".into()],
        )),
    }
    passes.push(pass(
        PassKind::NeighbourTextures,
        "per particle",
        vec![TEXTURES.into()],
    ));

    passes
}

/// What density, forces, the velocity update and integrate apply, in words, before the
/// boundary's share.
struct StageProse {
    density: Vec<String>,
    forces: Vec<String>,
    /// Gravity and damping: integrate's, or with DFSPH dfsph_predict's.
    velocity: Vec<String>,
    integrate: Vec<String>,
}

fn stage_prose(scene: &Scene) -> StageProse {
    let effects = &scene.effects;
    let pressure = &effects.pressure;
    let dfsph = pressure.dfsph();
    let mut density = vec![match scene.kernel {
        crate::scene::SmoothingKernel::Muller => {
            "density (W_poly6 over the neighbours, listed for the passes after it)".to_string()
        }
        crate::scene::SmoothingKernel::Wendland => {
            "density (Wendland C2 over the neighbours, listed for the passes after it)".to_string()
        }
    }];
    let axes: Vec<&str> = ["x", "y", "z"]
        .iter()
        .zip(scene.periodic)
        .filter(|(_, p)| *p)
        .map(|(a, _)| *a)
        .collect();
    if !axes.is_empty() {
        density.push(format!(
            "periodic along {}: neighbours across the seam",
            axes.join(", ")
        ));
    }
    let mut forces = Vec::new();
    match dfsph {
        None => {
            density.push(format!(
                "pressure: {} (k = {} Pa, c = {:.2} m/s{})",
                pressure.method(),
                pressure.stiffness(scene.material.rest_density),
                pressure.speed_of_sound(scene.material.rest_density),
                if pressure.clamp_negative() {
                    ", negative pressure clamped"
                } else {
                    ""
                }
            ));
            forces.push(format!(
                "pressure force ({} form, {} gradient)",
                match effects.pressure.force() {
                    crate::scene::PressureForce::Harada => "harada",
                    crate::scene::PressureForce::Monaghan => "monaghan",
                },
                match scene.kernel {
                    crate::scene::SmoothingKernel::Muller => "spiky",
                    crate::scene::SmoothingKernel::Wendland => "wendland",
                }
            ));
        }
        Some(_) => {
            density.push("no equation of state (DFSPH solves for the pressure)".into());
            forces.push("no pressure term (DFSPH: the non-pressure forces only)".into());
        }
    }
    if let Some(v) = effects.viscosity {
        forces.push(match v {
            Viscosity::Muller(m) => format!("viscosity: muller (mu = {})", m.mu),
            Viscosity::Xsph(x) => format!("viscosity: xsph (epsilon = {})", x.epsilon),
            Viscosity::Artificial(a) => format!(
                "viscosity: artificial (alpha = {}, c = {} m/s)",
                a.alpha,
                a.speed_of_sound.unwrap_or_else(|| effects
                    .pressure
                    .speed_of_sound(scene.material.rest_density))
            ),
        });
    }
    if let Some(t) = effects.surface_tension {
        forces.push(format!(
            "surface tension: akinci (gamma = {}; cohesion + curvature)",
            t.gamma()
        ));
    }
    if scene.adaptive.is_some() {
        // The adaptive step's statistics come from the pass that has both values at hand.
        forces.push("largest speed and acceleration for the time step (atomic max)".into());
    }
    // Gravity and damping advance the velocity: in integrate, or with DFSPH in dfsph_predict
    // (before the constant-density solve), where integrate only moves the particles.
    let mut velocity = Vec::new();
    if let Some(g) = effects.gravity {
        velocity.push(format!("gravity {:?} m/s^2", g.acceleration));
    }
    if let Some(d) = effects.damping {
        velocity.push(format!(
            "damping: velocities decay at {} /s until t = {} s",
            d.rate, d.until
        ));
    }
    let mut integrate = match dfsph {
        None => std::mem::take(&mut velocity),
        Some(_) => {
            velocity.push("v* = v + dt a (non-pressure forces)".to_string());
            vec!["positions only (the velocity is advanced)".to_string()]
        }
    };
    if !axes.is_empty() {
        integrate.push(format!("positions wrap along {}", axes.join(", ")));
    }
    match scene.adaptive {
        Some(_) => integrate.push("symplectic Euler (dt from the clock)".to_string()),
        None => integrate.push(format!("symplectic Euler (dt = {} s)", scene.dt)),
    }
    StageProse {
        density,
        forces,
        velocity,
        integrate,
    }
}

/// The boundary's share of density, forces and integrate, in words.
fn boundary_prose(scene: &Scene, boundary: &BoundaryInfo, prose: &mut StageProse) {
    let effects = &scene.effects;
    let dfsph = effects.pressure.dfsph();
    let StageProse {
        density,
        forces,
        integrate,
        ..
    } = prose;
    match effects.boundary {
        BoundaryMethod::Impulse(b) => {
            density.push(format!(
                "boundary impulse: pseudo wall particle (scale {:.3})",
                boundary.wall_density_scale
            ));
            integrate.push(format!(
                "boundary impulse: collision with restitution {}",
                b.restitution
            ));
        }
        BoundaryMethod::Particles(b) => {
            density.push(match b.sampling {
                crate::scene::BoundarySampling::Surface => format!(
                    "boundary particles: density of {} samples (Akinci volumes x {:.3})",
                    boundary.samples, boundary.volume_scale
                ),
                crate::scene::BoundarySampling::Lattice => format!(
                    "boundary particles: density of {} samples on the fluid lattice, one kernel radius deep (a fluid particle's mass x {:.3})",
                    boundary.samples, boundary.volume_scale
                ),
            });
            let solved = b.pressure == crate::scene::SamplePressure::Solved;
            forces.push(format!(
                "boundary particles: {}{}",
                match (dfsph.is_some(), solved) {
                    (true, true) => "no pressure force here (the DFSPH solves give each sample a stiffness of its own: dfsph_walls after dfsph_factor and after each dfsph_source, reading the fluid within h from the step's lists, rho_w = rho0 + sum_f m W - (its rest fluid share) held to rho0, relaxed by half)",
                    (true, false) => "no pressure force here (the DFSPH solves push against the samples with each particle's own pressure mirrored)",
                    _ => "pressure force",
                },
                match (b.friction > 0.0, dfsph.is_some()) {
                    (true, _) => format!(", friction {}", b.friction),
                    // The shader skips the walk that would only sum zeros.
                    (false, true) => "; without friction no sample is walked here".to_string(),
                    (false, false) => String::new(),
                }
            ));
            integrate.push(guard_description(
                scene,
                if solved {
                    "at the wall faces"
                } else {
                    "half a spacing inside the walls"
                },
            ));
        }
        BoundaryMethod::DummyParticles(d) => {
            density.push(format!(
                "boundary dummy_particles: density of {} wall particles on the fluid lattice, one kernel radius deep (a fluid particle's mass each)",
                boundary.samples
            ));
            forces.push(format!(
                "boundary dummy_particles: pressure force with each wall particle's pressure and density (monaghan form), contact repulsion within {} spacings{}",
                crate::sim::params::CONTACT_RADIUS,
                match (d.slip, effects.viscosity) {
                    (crate::scene::Slip::No, Some(_)) =>
                        ", viscosity against the extrapolated wall velocity (no slip)",
                    (crate::scene::Slip::No, None) => ", no slip (no viscosity to apply it)",
                    (crate::scene::Slip::Free, _) => ", free slip",
                }
            ));
            integrate.push(format!(
                "face contact: within {} spacings of a wall face, pushed off by ({} c)^2/2 (1 - d/d0)^2",
                crate::sim::params::FACE_CONTACT_RANGE,
                d.face_contact_speed
            ));
            integrate.push(guard_description(scene, "at the wall faces"));
        }
    }
}

/// Dummy-particle walls: the wall_pressure pass, in words.
fn wall_pressure_pass(scene: &Scene) -> Option<PlannedPass> {
    let effects = &scene.effects;
    if let BoundaryMethod::DummyParticles(d) = effects.boundary {
        let state = match d.pressure {
            crate::scene::WallPressure::Conservative => {
                "wall density rho_w = rho0 sum_f m W / (its rest lattice's sum), pressure from the equation of state (conservative)".to_string()
            }
            crate::scene::WallPressure::Extrapolated => format!(
                "wall pressure p_w = (sum_f p_f W + (g . sum_f rho_f (x_w - x_f) W)) / sum_f W over the fluid (Adami 2012){}, density from the equation of state",
                if effects.pressure.clamp_negative() { ", clamped at zero" } else { "" }
            ),
        };
        return Some(pass(
            PassKind::WallPressure,
            "per sample",
            vec![format!(
                "{state}{}",
                match d.slip {
                    crate::scene::Slip::No => "; velocity -sum_f v_f W / sum_f W (no slip)",
                    crate::scene::Slip::Free => "",
                }
            )],
        ));
    }
    None
}

fn solve_description(solve: Solve, d: &crate::scene::DfsphParams) -> Vec<String> {
    let (what, residual, tolerance) = match solve {
        Solve::Divergence => (
            "divergence-free solve",
            "max(D rho/Dt, 0) dt / rho0",
            d.divergence_tolerance,
        ),
        Solve::Density => (
            "constant-density solve",
            "max(rho* - rho0, 0) / rho0",
            d.density_tolerance,
        ),
    };
    vec![format!(
            "{what}: {}Jacobi iterations of dfsph_source + dfsph_correct until the average {residual} <= {tolerance} ({} to {} iterations; convergence judged on the GPU by dfsph_check)",
            if d.warm_start {
                "warm start from the last step's pressure, then "
            } else {
                ""
            },
            d.min_iterations,
            d.max_iterations,
        )]
}

impl Plan {
    pub fn new(
        scene: &Scene,
        particles: u64,
        grid: Grid,
        search: NeighbourSearch,
        cell_order: CellOrder,
        boundary: &BoundaryInfo,
    ) -> Self {
        let effects = &scene.effects;
        let dfsph = effects.pressure.dfsph();
        let mut passes = sort_passes(grid, search, cell_order);
        let mut prose = stage_prose(scene);
        boundary_prose(scene, boundary, &mut prose);
        let StageProse {
            density,
            forces,
            velocity,
            mut integrate,
        } = prose;
        passes.push(pass(PassKind::Density, "per particle", density));
        if let Some(c) = effects.gradient_correction {
            passes.push(pass(
                PassKind::GradientCorrection,
                "per particle",
                vec![format!(
                    "kernel gradient correction: {} (L_i = (sum V_j grad W_ij x (x_j - x_i))^-1 over fluid and boundary, identity where det < {}), applied to every pressure gradient",
                    c.method(),
                    c.min_determinant()
                )],
            ));
        }
        passes.extend(wall_pressure_pass(scene));
        if let Some(d) = &dfsph {
            passes.push(pass(
                PassKind::DfsphFactor,
                "per particle",
                vec![
                    format!(
                        "alpha_i = rho_i / (GF.GD + sum m^2 gF.gD) ({})",
                        match scene.kernel {
                            crate::scene::SmoothingKernel::Muller => {
                                "poly6 density gradient, spiky force gradient"
                            }
                            crate::scene::SmoothingKernel::Wendland => "Wendland C2 gradients",
                        }
                    ),
                    if scene.effects.dfsph_solved_walls() {
                        "the static boundary gradients, each wall particle's fluid neighbours and each particle's wall neighbours listed for the solves' iterations"
                    } else {
                        "the static boundary gradients kept for the solves' iterations"
                    }
                    .into(),
                ],
            ));
            if d.divergence_solve {
                passes.push(pass(
                    PassKind::DivergenceSolve,
                    "iterations",
                    solve_description(Solve::Divergence, d),
                ));
            }
        }
        if effects.surface_tension.is_some() {
            passes.push(pass(
                PassKind::SurfaceNormals,
                "per particle",
                vec!["surface normals n = h sum m/rho grad W_poly6 (for surface tension)".into()],
            ));
        }
        passes.push(pass(PassKind::Forces, "per particle", forces));
        if let Some(probes) = &scene.probes {
            passes.push(pass(
                PassKind::Probes,
                "one workgroup",
                vec![format!(
                    "{} probes ({}) sampled {}: Shepard-interpolated over the fluid at each point, the free surface along each gauge, the wall particles' pair forces on each obstacle",
                    probes.probes.len(),
                    probes.kinds().join(", "),
                    match probes.interval {
                        Some(t) => format!("every {t} s"),
                        None => "every step".into(),
                    }
                )],
            ));
        }
        if let Some(a) = scene.adaptive {
            passes.push(pass(
                PassKind::TimeStep,
                "one thread",
                vec![format!(
                    "adaptive dt = min(cfl {} h / (c + v_max), {} sqrt(h / a_max), viscous limit, {} s), at least {} s, landing on each frame",
                    a.cfl, a.force_factor, scene.dt, a.min_dt
                )],
            ));
        }
        if let Some(d) = &dfsph {
            passes.push(pass(PassKind::DfsphPredict, "per particle", velocity));
            passes.push(pass(
                PassKind::DensitySolve,
                "iterations",
                solve_description(Solve::Density, d),
            ));
        }
        if search == NeighbourSearch::Grid {
            integrate.push(
                "the next step's cell counts (so grid_count runs only in the first step of a submission)"
                    .into(),
            );
        }
        passes.push(pass(PassKind::Integrate, "per particle", integrate));

        let buffers = BufferLayout::new(scene, particles, grid, boundary.samples);

        Plan {
            scene: scene.name.clone(),
            particles,
            grid,
            search,
            cell_order,
            specialisation: Specialisation {
                adaptive: scene.adaptive.is_some(),
                periodic: scene.periodic,
                kernel: scene.kernel,
                obstacles: !scene.obstacles.is_empty(),
                lifted_obstacles: scene.has_lifted_obstacles(),
                ..Specialisation::for_effects(effects)
            },
            passes,
            buffers,
        }
    }

    /// Whether any pass applies something whose description contains `word`.
    pub fn applies(&self, word: &str) -> bool {
        self.passes
            .iter()
            .flat_map(|p| &p.applies)
            .any(|a| a.contains(word))
    }

    pub fn total_buffer_bytes(&self) -> u64 {
        self.buffers.total_bytes()
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = self.grid.dims;
        writeln!(
            f,
            "plan for {}: {} particles, grid {} x {} x {} = {} cells",
            self.scene,
            self.particles,
            d[0],
            d[1],
            d[2],
            self.grid.cell_count()
        )?;
        let name_width = self
            .passes
            .iter()
            .map(|p| p.kind.name().len())
            .max()
            .unwrap_or(0)
            .max(16);
        for (i, p) in self.passes.iter().enumerate() {
            writeln!(
                f,
                "  {:>2}. {:<name_width$} {:<13} {}",
                i + 1,
                p.kind.name(),
                p.over,
                p.applies.join("; ")
            )?;
        }
        writeln!(
            f,
            "  per frame: watchdog (non-finite values, particles a kernel radius outside the domain, Courant number above {}; a 64-byte report read back)",
            crate::sim::watchdog::COURANT_LIMIT
        )?;
        let total = self.total_buffer_bytes();
        write!(
            f,
            "  buffers: {total} bytes in all, {:.1} per particle:",
            total as f64 / self.particles.max(1) as f64
        )?;
        let buffers = self.buffers.buffers();
        let buffer_width = buffers.iter().map(|b| b.name.len()).max().unwrap_or(0);
        for b in buffers {
            write!(f, "\n    {:<buffer_width$} {:>12} B", b.name, b.bytes)?;
        }
        Ok(())
    }
}
