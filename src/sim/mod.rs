//! The GPU simulation: data (buffers) apart from passes (pipelines), and a step that reads as a
//! list of passes.

pub mod boundary;
pub mod calibration;
pub mod data;
pub mod dfsph;
pub mod dfsph_solver;
mod diagnostics;
pub mod effect;
pub mod init;
pub mod layout;
pub mod moving;
mod options;
pub mod params;
pub mod passes;
pub mod plan;
pub mod probes;
pub mod registry;
pub mod smoothing;
pub mod snapshot;
pub mod step;
pub(crate) mod stepping;
pub mod watchdog;

use std::rc::Rc;

use crate::error::Result;
use crate::gpu::{read_buffer_as, GpuContext};
use crate::scene::Scene;
use data::SimData;
use dfsph::{DfsphFrameLog, DfsphSettings};
use dfsph_solver::DfsphSolver;
use params::{Grid, Particle, SimParams};
use passes::watchdog::Watchdog;
use plan::{BoundaryInfo, PassKind, Plan};
use step::Step;

pub use options::{CellOrder, CellSize, DensityWalk, NeighbourSearch, SimOptions};

/// Steps recorded into one command buffer; bounds the work in flight per submission.
const STEPS_PER_SUBMIT: u32 = 25;

pub struct Simulation {
    pub params: SimParams,
    pub grid: Grid,
    pub plan: Plan,
    data: SimData,
    /// The plan's passes, built.
    step: Step,
    watchdog: Watchdog,
    /// DFSPH scenes: the solver the step's solves record.
    dfsph: Option<Rc<DfsphSolver>>,
    /// Step count and clock when the checkpoint buffer was filled.
    saved: Option<(u64, Option<params::Clock>)>,
    /// Probe rows read back since the last `take_probe_rows`, and how many of them the last
    /// checkpoint had (a restore drops the rest).
    probe_rows_pending: Vec<probes::ProbeRow>,
    probe_rows_at_checkpoint: usize,
    steps_done: u64,
    /// Adaptive runs: the GPU clock as last read.
    clock: Option<params::Clock>,
    damping: Option<crate::scene::Damping>,
    /// Asked between submissions: whether the run should stop now.
    stop_requested: Option<fn() -> bool>,
    /// When the frame being advanced began, so that only a long one is given up on a stop.
    frame_started: std::time::Instant,
    /// Steps a submission holds while a stop may be requested: from one, more while they are
    /// quick, up to `STEPS_PER_SUBMIT`.
    steps_per_submit: u32,
}

/// What advancing to one output frame took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameStats {
    pub steps: u64,
    pub dt_min: f32,
    pub dt_max: f32,
    /// DFSPH: the frame's solves in brief (per step in `Simulation::dfsph_frame_log`).
    pub dfsph: Option<dfsph::DfsphSummary>,
}

impl Simulation {
    /// The plan a scene's step would run, without touching the GPU.
    pub fn plan(scene: &Scene, particles: u64, options: SimOptions) -> Plan {
        let grid = options.grid(scene);
        let samples = boundary::boundary_samples(scene, grid);
        Self::plan_with(scene, particles, options, samples.as_ref())
    }

    fn plan_with(
        scene: &Scene,
        particles: u64,
        options: SimOptions,
        samples: Option<&boundary::BoundarySamples>,
    ) -> Plan {
        let grid = options.grid(scene);
        let params = SimParams::new(scene, grid, particles as u32, 0.0);
        let info = BoundaryInfo {
            wall_density_scale: params.wall_density_scale,
            samples: samples.map(|s| s.samples.len()).unwrap_or(0),
            volume_scale: samples.map(|s| s.volume_scale).unwrap_or(0.0),
        };
        Plan::new(
            scene,
            particles,
            grid,
            options.search,
            options.cell_order,
            &info,
        )
    }

    /// The scene's initial lattice on the GPU.
    pub fn new(ctx: &GpuContext, scene: &Scene, options: impl Into<SimOptions>) -> Result<Self> {
        let options = options.into();
        data::check_limits(
            ctx,
            &scene.source,
            scene.fluid_particle_count(),
            options.grid(scene),
        )?;
        let particles = init::lattice_particles(scene);
        Self::with_particles(ctx, scene, &particles, options)
    }

    /// A given initial state (ids as given) with the scene's physics.
    pub fn with_particles(
        ctx: &GpuContext,
        scene: &Scene,
        particles: &[Particle],
        options: impl Into<SimOptions>,
    ) -> Result<Self> {
        let options = options.into();
        let grid = options.grid(scene);
        data::check_limits(ctx, &scene.source, particles.len() as u64, grid)?;
        let dfsph_params = scene.effects.pressure.dfsph();
        if dfsph_params.is_some() && options.search == NeighbourSearch::AllPairs {
            return Err(crate::error::Error::InvalidOption {
                option: "--all-pairs".into(),
                problem: "the DFSPH solver finds neighbours in the grid only; the all-pairs search is an ablation of the WCSPH passes".into(),
            });
        }
        let mass = calibration::lattice_calibrated_mass(scene);
        let params = SimParams::new(scene, grid, particles.len() as u32, mass);
        let samples = boundary::boundary_samples(scene, grid);
        let own_pressure_walls = match &samples {
            Some(s) if scene.effects.dfsph_solved_walls() => s.samples.len() as u32,
            _ => 0,
        };
        let dfsph_settings = dfsph_params
            .map(|d| DfsphSettings::new(&d, particles.len() as u32, own_pressure_walls));
        data::check_layout(
            &ctx.limits,
            scene,
            particles.len() as u64,
            grid,
            samples.as_ref().map_or(0, |s| s.samples.len()),
        )?;
        let plan = Self::plan_with(scene, particles.len() as u64, options, samples.as_ref());
        let probe_table = scene
            .probes
            .as_ref()
            .zip(plan.buffers.probes.as_ref())
            .map(|(probes, layout)| probes::ProbeTable::new(scene, probes, layout.capacity));
        let data = SimData::new(
            ctx,
            &plan.buffers,
            data::InitialContents {
                params: &params,
                particles,
                boundary: samples.as_ref(),
                obstacles: &scene.obstacles,
                obstacle_lift_speeds: &scene.obstacle_lift_speeds_all(),
                dfsph: dfsph_settings.as_ref(),
                probes: probe_table.as_ref(),
                effects: registry::contents(scene),
            },
        );
        let device = &ctx.device;
        let dfsph = dfsph_settings
            .map(|settings| {
                DfsphSolver::new(
                    device,
                    &data,
                    plan.specialisation,
                    settings,
                    options.dfsph_check,
                )
                .map(Rc::new)
            })
            .transpose()?;
        let shared_walk = options.density_walk.shared_lanes(&ctx.adapter_info);
        let step = Step::build(device, &plan, &data, dfsph.as_ref(), shared_walk)?;
        Ok(Self {
            step,
            watchdog: Watchdog::new(device, &data)?,
            dfsph,
            saved: None,
            probe_rows_pending: Vec::new(),
            probe_rows_at_checkpoint: 0,
            clock: data.adaptive.as_ref().map(|a| {
                let clock = params::Clock {
                    time: 0.0,
                    dt: scene.dt,
                    frame_end: 0.0,
                    steps: 0,
                    dt_min: f32::MAX,
                    dt_max: 0.0,
                    _pad: [0; 2],
                };
                ctx.queue
                    .write_buffer(&a.clock, 0, bytemuck::bytes_of(&clock));
                clock
            }),
            params,
            grid,
            plan,
            data,
            steps_done: 0,
            damping: scene.effects.damping,
            stop_requested: None,
            frame_started: std::time::Instant::now(),
            steps_per_submit: 1,
        })
    }

    pub fn search(&self) -> NeighbourSearch {
        self.plan.search
    }

    pub fn cell_order(&self) -> CellOrder {
        self.plan.cell_order
    }

    pub fn particle_count(&self) -> u32 {
        self.params.particle_count
    }

    pub fn steps_done(&self) -> u64 {
        match &self.clock {
            Some(c) => c.steps as u64,
            None => self.steps_done,
        }
    }

    pub fn simulated_time(&self) -> f64 {
        match &self.clock {
            Some(c) => c.time as f64,
            None => self.steps_done as f64 * self.params.dt as f64,
        }
    }

    /// The current state, in the layout the renderer draws as instances.
    pub fn particle_buffer(&self) -> &wgpu::Buffer {
        &self.data.particles
    }

    /// Records the planned pass of this kind; false when the plan has none.
    pub fn record_pass(&self, encoder: &mut wgpu::CommandEncoder, kind: PassKind) -> bool {
        self.record_planned(encoder, |k| k == kind) > 0
    }

    /// Reads and clears the GPU's per-step DFSPH log (None for other solvers); the records stay
    /// available as `dfsph_frame_log` until the next read.
    pub fn read_dfsph_log(&mut self, ctx: &GpuContext) -> Result<Option<dfsph::DfsphSummary>> {
        self.dfsph.as_ref().map(|d| d.read_log(ctx)).transpose()
    }

    /// DFSPH: the solver's settings as the GPU has them.
    pub fn dfsph_settings(&self) -> Option<DfsphSettings> {
        self.dfsph.as_ref().map(|d| d.settings)
    }

    /// DFSPH: the per-step records of the frame last stepped to.
    pub fn dfsph_frame_log(&self) -> Option<DfsphFrameLog> {
        self.dfsph.as_ref().map(|d| d.last_frame())
    }

    fn record_planned(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        which: impl Fn(PassKind) -> bool,
    ) -> usize {
        self.step.record(encoder, &self.data, &self.params, which)
    }

    /// The plan's sort passes: `particles` into `sorted` by cell.
    pub fn record_sort(&self, encoder: &mut wgpu::CommandEncoder) {
        self.record_planned(encoder, |k| {
            matches!(
                k,
                PassKind::GridCount
                    | PassKind::Scan
                    | PassKind::Reorder
                    | PassKind::SortCells
                    | PassKind::CopyUnsorted
                    | PassKind::NeighbourTextures
            )
        });
    }

    /// Density (after the moving solids' poses it reads), followed by the gradient correction
    /// matrices the pressure passes read when the scene corrects and the dummy wall particles'
    /// state when the walls are made of them.
    pub fn record_density(&self, encoder: &mut wgpu::CommandEncoder) {
        self.record_planned(encoder, |k| {
            matches!(
                k,
                PassKind::SolidPoses
                    | PassKind::Density
                    | PassKind::GradientCorrection
                    | PassKind::WallPressure
            )
        });
    }

    /// The forces pass, preceded by the surface normals it reads when the scene has surface
    /// tension.
    pub fn record_forces(&self, encoder: &mut wgpu::CommandEncoder) {
        self.record_planned(encoder, |k| {
            matches!(k, PassKind::SurfaceNormals | PassKind::Forces)
        });
    }

    pub fn record_integrate(&self, encoder: &mut wgpu::CommandEncoder) {
        self.record_pass(encoder, PassKind::Integrate);
    }

    /// One time step: the plan's passes in order. `counted`: the step recorded just before it
    /// left the particles counted into their cells (integrate does with the grid search), so
    /// its grid_count pass is left out.
    pub fn record_step(&self, encoder: &mut wgpu::CommandEncoder, counted: bool) {
        self.record_planned(encoder, |kind| !(counted && kind == PassKind::GridCount));
    }

    /// Computes density and pressure of the current state without moving it, so the initial
    /// frame is rendered and exported with real values. Leaves the state in sorted order.
    pub fn prime(&self, ctx: &GpuContext) {
        self.run_recorded(ctx, |encoder| {
            self.record_sort(encoder);
            self.record_density(encoder);
            encoder.copy_buffer_to_buffer(
                &self.data.sorted,
                0,
                &self.data.particles,
                0,
                self.data.particles.size(),
            );
        });
    }

    /// Runs one recorded piece of work (a single stage, in tests) and waits for it.
    pub fn run_recorded(&self, ctx: &GpuContext, record: impl FnOnce(&mut wgpu::CommandEncoder)) {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        record(&mut encoder);
        ctx.queue.submit([encoder.finish()]);
        ctx.wait_idle();
    }

    /// The state between steps: every particle but the removed (those that left a domain
    /// without walls).
    pub fn read_particles(&self, ctx: &GpuContext) -> Result<Vec<Particle>> {
        let mut particles: Vec<Particle> =
            read_buffer_as(&ctx.device, &ctx.queue, &self.data.particles)
                .map(|v| truncate(v, self.particle_count()))?;
        particles.retain(|p| !p.is_removed());
        Ok(particles)
    }
}

fn truncate<T>(mut v: Vec<T>, len: u32) -> Vec<T> {
    v.truncate(len as usize);
    v
}
