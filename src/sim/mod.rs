//! The GPU simulation: data (buffers) apart from passes (pipelines), and a step that reads as a
//! list of passes.

pub mod boundary;
pub mod data;
pub mod dfsph;
pub mod init;
pub mod params;
pub mod passes;
pub mod plan;
pub mod smoothing;
pub mod watchdog;

use crate::error::Result;
use crate::gpu::{read_buffer_as, GpuContext};
use crate::scene::Scene;
use data::SimData;
use dfsph::{DfsphCheck, DfsphFrameLog, DfsphLogHeader, DfsphSettings, Solve, StepRecord};
use params::{Grid, Particle, SimParams};
use passes::dfsph_check::CheckStage;
use passes::{
    density::Density, dfsph_check::DfsphCheck as DfsphCheckPass, dfsph_correct::DfsphCorrect,
    dfsph_factor::DfsphFactor, dfsph_predict::DfsphPredict, dfsph_source::DfsphSource,
    dfsph_warm_start::DfsphWarmStart, forces::Forces, gradient_correction::GradientCorrection,
    grid_count::GridCount, integrate::Integrate, reorder::Reorder, scan::Scan,
    sort_cells::SortCells, step_stats::StepStats, surface_normals::SurfaceNormals,
    time_step::TimeStep, wall_pressure::WallPressure, watchdog::Watchdog,
};
use plan::{BoundaryInfo, PassKind, Plan};

/// How density and forces find neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NeighbourSearch {
    /// Counting sort into a uniform grid, then the 27 surrounding cells (the paper's method).
    #[default]
    Grid,
    /// Every particle against every other, without sorting: the paper's ablation baseline.
    AllPairs,
}

impl NeighbourSearch {
    pub(crate) fn all_pairs_constant(self) -> f64 {
        match self {
            NeighbourSearch::Grid => 0.0,
            NeighbourSearch::AllPairs => 1.0,
        }
    }
}

/// The order of particles inside a grid cell after the sort.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CellOrder {
    /// By particle id: float sums, hence whole runs, are bit-reproducible on one adapter.
    #[default]
    ById,
    /// Whatever order the atomic count produced (the paper's sort): a little cheaper, but runs
    /// of one scene may differ in the last bits and then diverge.
    Arbitrary,
}

/// How a simulation is built beyond what its scene says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SimOptions {
    pub search: NeighbourSearch,
    pub cell_order: CellOrder,
    /// DFSPH scenes: how the host learns that a solve has converged.
    pub dfsph_check: DfsphCheck,
    /// The grid's cell width.
    pub cell_size: CellSize,
}

/// The width of the sort's grid cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CellSize {
    /// One kernel radius (the paper's, the default): 27 cells searched.
    #[default]
    KernelRadius,
    /// Half a kernel radius: 125 cells of an eighth the volume, ~42% less space searched for
    /// the same neighbours in more, shorter ranges; 7-18% faster steps on lavapipe
    /// (docs/benchmarks.md, which also says why it is not the default yet).
    HalfKernelRadius,
}

impl CellSize {
    pub fn cells_per_kernel_radius(self) -> u32 {
        match self {
            CellSize::KernelRadius => 1,
            CellSize::HalfKernelRadius => 2,
        }
    }
}

impl SimOptions {
    /// The grid these options sort a scene into.
    pub fn grid(&self, scene: &Scene) -> Grid {
        Grid::with_cells(scene, self.cell_size.cells_per_kernel_radius())
    }
}

impl From<NeighbourSearch> for SimOptions {
    fn from(search: NeighbourSearch) -> Self {
        Self {
            search,
            ..Default::default()
        }
    }
}

/// Steps recorded into one command buffer; bounds the work in flight per submission.
const STEPS_PER_SUBMIT: u32 = 25;

pub struct Simulation {
    pub params: SimParams,
    pub grid: Grid,
    pub plan: Plan,
    data: SimData,
    grid_count: GridCount,
    scan: Scan,
    reorder: Reorder,
    sort_cells: SortCells,
    density: Density,
    gradient_correction: Option<GradientCorrection>,
    wall_pressure: Option<WallPressure>,
    surface_normals: Option<SurfaceNormals>,
    forces: Forces,
    step_stats: Option<StepStats>,
    time_step: Option<TimeStep>,
    integrate: Integrate,
    watchdog: Watchdog,
    dfsph: Option<DfsphPasses>,
    /// Step count and clock when the checkpoint buffer was filled.
    saved: Option<(u64, Option<params::Clock>)>,
    steps_done: u64,
    /// Adaptive runs: the GPU clock as last read.
    clock: Option<params::Clock>,
    damping: Option<crate::scene::Damping>,
}

/// The DFSPH passes, when the scene's pressure model is DFSPH.
struct DfsphPasses {
    settings: DfsphSettings,
    check_mode: DfsphCheck,
    factor: DfsphFactor,
    warm_start: DfsphWarmStart,
    source: DfsphSource,
    correct: DfsphCorrect,
    check: DfsphCheckPass,
    predict: DfsphPredict,
    /// The per-step records of the last frame, as read from the GPU log.
    last_frame: DfsphFrameLog,
    /// Iterations recorded per solve and step on the GPU ([divergence, density]):
    /// max_iterations, or fewer with `DfsphCheck::Trimmed`.
    recorded_iterations: [u32; 2],
    /// Frames redone because a solve ran out of recorded iterations.
    redone_frames: u32,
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
            init::lattice_particle_count(scene),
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
        data::check_limits(ctx, particles.len() as u64, grid)?;
        let dfsph_params = scene.effects.pressure.dfsph();
        if dfsph_params.is_some() && options.search == NeighbourSearch::AllPairs {
            return Err(crate::error::Error::InvalidOption {
                option: "--all-pairs".into(),
                problem: "the DFSPH solver finds neighbours in the grid only; the all-pairs search is an ablation of the WCSPH passes".into(),
            });
        }
        let dfsph_settings = dfsph_params.map(|d| DfsphSettings::new(&d, particles.len() as u32));
        let mass = init::lattice_calibrated_mass(scene);
        let params = SimParams::new(scene, grid, particles.len() as u32, mass);
        let samples = boundary::boundary_samples(scene, grid);
        let plan = Self::plan_with(scene, particles.len() as u64, options, samples.as_ref());
        let data = SimData::new(
            ctx,
            &plan,
            &params,
            particles,
            samples.as_ref(),
            &scene.obstacles,
            dfsph_settings.as_ref(),
        );
        let device = &ctx.device;
        let spec = plan.specialisation;
        let dfsph = dfsph_settings.map(|settings| DfsphPasses {
            settings,
            check_mode: options.dfsph_check,
            factor: DfsphFactor::new(device, &data, spec).expect("dfsph buffers"),
            warm_start: DfsphWarmStart::new(device, &data, spec).expect("dfsph buffers"),
            source: DfsphSource::new(device, &data, spec).expect("dfsph buffers"),
            correct: DfsphCorrect::new(device, &data, spec).expect("dfsph buffers"),
            check: DfsphCheckPass::new(device, &data, spec).expect("dfsph buffers"),
            predict: DfsphPredict::new(device, &data, spec).expect("dfsph buffers"),
            last_frame: DfsphFrameLog::default(),
            recorded_iterations: {
                let cap = match options.dfsph_check {
                    DfsphCheck::Trimmed { first_cap } if first_cap > 0 => {
                        first_cap.min(settings.max_iterations)
                    }
                    _ => settings.max_iterations,
                };
                [cap; 2]
            },
            redone_frames: 0,
        });
        Ok(Self {
            grid_count: GridCount::new(device, &data),
            scan: Scan::new(device, &data),
            reorder: Reorder::new(device, &data),
            sort_cells: SortCells::new(device, &data),
            density: Density::new(device, &data, spec, options.search),
            gradient_correction: GradientCorrection::new(device, &data, spec),
            wall_pressure: WallPressure::new(device, &data, spec),
            surface_normals: SurfaceNormals::new(device, &data, spec),
            forces: Forces::new(device, &data, spec, options.search),
            step_stats: StepStats::new(device, &data),
            time_step: TimeStep::new(device, &data),
            integrate: Integrate::new(device, &data, spec),
            watchdog: Watchdog::new(device, &data),
            dfsph,
            saved: None,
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

    /// The GPU clock of an adaptive run, read back now.
    pub fn read_clock(&self, ctx: &GpuContext) -> Result<Option<params::Clock>> {
        match &self.data.adaptive {
            Some(a) => Ok(Some(
                read_buffer_as::<params::Clock>(&ctx.device, &ctx.queue, &a.clock)?[0],
            )),
            None => Ok(None),
        }
    }

    /// Steps until simulated time `time`. Fixed steps: as many as land nearest to it. Adaptive
    /// steps: batches sized from the last step until the GPU clock reports the time reached (the
    /// last step is shortened to land on it; a batch's surplus steps stand still).
    pub fn advance_to(&mut self, ctx: &GpuContext, time: f64) -> Result<FrameStats> {
        let Some((max, recorded)) = self.dfsph.as_ref().and_then(|d| match d.check_mode {
            DfsphCheck::Trimmed { .. } => Some((d.settings.max_iterations, d.recorded_iterations)),
            _ => None,
        }) else {
            return self.advance_frame(ctx, time);
        };
        let trimmed = recorded != [max; 2];
        if trimmed {
            self.checkpoint(ctx);
        }
        let mut stats = self.advance_frame(ctx, time)?;
        let d = self.dfsph.as_mut().expect("dfsph passes");
        if trimmed && d.last_frame.cut_short > 0 {
            // Some solve needed more than was recorded: the same frame again, all recorded.
            d.recorded_iterations = [max; 2];
            d.redone_frames += 1;
            self.restore_checkpoint(ctx);
            stats = self.advance_frame(ctx, time)?;
        }
        let d = self.dfsph.as_mut().expect("dfsph passes");
        let steps = &d.last_frame.steps;
        let largest_divergence = steps.iter().map(|r| r.divergence_iterations).max();
        let largest_density = steps.iter().map(|r| r.density_iterations).max();
        if let (Some(div), Some(den)) = (largest_divergence, largest_density) {
            d.recorded_iterations = [
                DfsphCheck::trimmed_cap(div, max),
                DfsphCheck::trimmed_cap(den, max),
            ];
        }
        Ok(stats)
    }

    /// Iterations recorded per step for the next frame's [divergence, density] solves.
    pub fn dfsph_recorded_iterations(&self) -> Option<[u32; 2]> {
        self.dfsph.as_ref().map(|d| d.recorded_iterations)
    }

    /// Frames redone with every iteration recorded (`DfsphCheck::Trimmed`).
    pub fn dfsph_redone_frames(&self) -> u32 {
        self.dfsph.as_ref().map_or(0, |d| d.redone_frames)
    }

    fn advance_frame(&mut self, ctx: &GpuContext, time: f64) -> Result<FrameStats> {
        let Some(mut clock) = self.clock else {
            let target = (time / self.params.dt as f64).round() as u64;
            let steps = target.saturating_sub(self.steps_done);
            self.run_steps(ctx, steps as u32);
            let dt = self.params.dt;
            return Ok(FrameStats {
                steps,
                dt_min: dt,
                dt_max: dt,
                dfsph: self.read_dfsph_log(ctx)?,
            });
        };
        let adaptive = self.data.adaptive.as_ref().expect("adaptive buffers");
        let start_steps = clock.steps;
        // The largest step of the last frame estimates the next steps (the last step of a
        // frame is shortened to land on it, so it is no estimate).
        let mut estimate = if clock.dt_max > 0.0 {
            clock.dt_max
        } else {
            self.params.dt
        } as f64;
        clock.frame_end = time as f32;
        clock.dt_min = f32::MAX;
        clock.dt_max = 0.0;
        ctx.queue
            .write_buffer(&adaptive.clock, 0, bytemuck::bytes_of(&clock));
        let mut guard = 0u64;
        while clock.time < clock.frame_end {
            let remaining = (clock.frame_end - clock.time) as f64;
            let batch = ((remaining / estimate).ceil() as u32).clamp(1, 200);
            self.run_steps(ctx, batch);
            clock = self.read_clock(ctx)?.expect("adaptive clock");
            if clock.dt_max > 0.0 {
                estimate = clock.dt_min.max(self.params.min_dt) as f64;
            }
            guard += batch as u64;
            if guard > 100_000_000 {
                break;
            }
        }
        self.clock = Some(clock);
        Ok(FrameStats {
            steps: (clock.steps - start_steps) as u64,
            dt_min: if clock.dt_min == f32::MAX {
                0.0
            } else {
                clock.dt_min
            },
            dt_max: clock.dt_max,
            dfsph: self.read_dfsph_log(ctx)?,
        })
    }

    /// Copies the current state into the checkpoint buffer (on the GPU), to go back to if the
    /// next frame fails.
    pub fn checkpoint(&mut self, ctx: &GpuContext) {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(
            &self.data.particles,
            0,
            &self.data.checkpoint,
            0,
            self.data.particles.size(),
        );
        ctx.queue.submit([encoder.finish()]);
        self.saved = Some((self.steps_done, self.clock));
    }

    /// Goes back to the last checkpoint: state, step count and clock. False without one.
    pub fn restore_checkpoint(&mut self, ctx: &GpuContext) -> bool {
        let Some((steps, clock)) = self.saved else {
            return false;
        };
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(
            &self.data.checkpoint,
            0,
            &self.data.particles,
            0,
            self.data.particles.size(),
        );
        ctx.queue.submit([encoder.finish()]);
        self.steps_done = steps;
        self.clock = clock;
        if let (Some(clock), Some(adaptive)) = (clock, &self.data.adaptive) {
            ctx.queue
                .write_buffer(&adaptive.clock, 0, bytemuck::bytes_of(&clock));
        }
        true
    }

    /// The state of the last checkpoint.
    pub fn read_checkpoint(&self, ctx: &GpuContext) -> Result<Vec<Particle>> {
        read_buffer_as(&ctx.device, &ctx.queue, &self.data.checkpoint)
            .map(|v| truncate(v, self.particle_count()))
    }

    /// The watchdog's verdict on the current state, with the guard events since the last
    /// check; `dt_max` is the largest step taken since the last check. Reads back 32 bytes.
    pub fn health(&self, ctx: &GpuContext, dt_max: f32) -> Result<watchdog::Health> {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        self.watchdog
            .record(&ctx.queue, &mut encoder, &self.data, self.particle_count());
        ctx.queue.submit([encoder.finish()]);
        let report = read_buffer_as::<watchdog::WatchdogReport>(
            &ctx.device,
            &ctx.queue,
            &self.data.watchdog_report,
        )?[0];
        // The next report counts the next frame's guard events.
        ctx.queue
            .write_buffer(&self.data.guard_events, 0, bytemuck::bytes_of(&0u32));
        Ok(watchdog::Health::new(&report, &self.params, dt_max))
    }

    /// Halves the adaptive step's CFL factor and its largest step, for a retried frame; returns
    /// the new (cfl, largest step).
    pub fn tighten_time_step(&mut self, ctx: &GpuContext) -> (f32, f32) {
        self.params.cfl *= 0.5;
        self.params.dt *= 0.5;
        self.params.min_dt = self.params.min_dt.min(self.params.dt);
        ctx.queue
            .write_buffer(&self.data.params, 0, bytemuck::bytes_of(&self.params));
        (self.params.cfl, self.params.dt)
    }

    /// The settling phase holds for whole calls of `step` (an adaptive frame's batches) that
    /// begin before its end.
    fn update_damping(&mut self, ctx: &GpuContext) {
        let Some(damping) = self.damping else {
            return;
        };
        let rate = if self.simulated_time() < damping.until as f64 - 1e-9 {
            damping.rate
        } else {
            0.0
        };
        if rate != self.params.damping_rate {
            self.params.damping_rate = rate;
            ctx.queue
                .write_buffer(&self.data.params, 0, bytemuck::bytes_of(&self.params));
        }
    }

    /// The current state, in the layout the renderer draws as instances.
    pub fn particle_buffer(&self) -> &wgpu::Buffer {
        &self.data.particles
    }

    /// Records one planned pass.
    pub fn record_pass(&self, encoder: &mut wgpu::CommandEncoder, kind: PassKind) {
        let n = self.particle_count();
        match kind {
            PassKind::GridCount => self.grid_count.record(encoder, &self.data, n),
            PassKind::Scan => self.scan.record(encoder),
            PassKind::Reorder => self.reorder.record(encoder, n),
            PassKind::SortCells => self.sort_cells.record(encoder, self.params.cell_count),
            PassKind::CopyUnsorted => encoder.copy_buffer_to_buffer(
                &self.data.particles,
                0,
                &self.data.sorted,
                0,
                self.data.particles.size(),
            ),
            PassKind::Density => self.density.record(encoder, n),
            PassKind::GradientCorrection => {
                if let Some(p) = &self.gradient_correction {
                    p.record(encoder, n)
                }
            }
            PassKind::WallPressure => {
                if let Some(p) = &self.wall_pressure {
                    p.record(encoder)
                }
            }
            PassKind::SurfaceNormals => {
                if let Some(p) = &self.surface_normals {
                    p.record(encoder, n)
                }
            }
            PassKind::Forces => self.forces.record(encoder, n),
            PassKind::StepStats => {
                if let Some(p) = &self.step_stats {
                    p.record(encoder, &self.data, n)
                }
            }
            PassKind::TimeStep => {
                if let Some(p) = &self.time_step {
                    p.record(encoder)
                }
            }
            PassKind::Integrate => self.integrate.record(encoder, n),
            PassKind::DfsphFactor => {
                if let Some(d) = &self.dfsph {
                    d.factor.record(encoder, n)
                }
            }
            PassKind::DfsphPredict => {
                if let Some(d) = &self.dfsph {
                    d.predict.record(encoder, n)
                }
            }
            PassKind::DivergenceSolve => self.record_solve(encoder, Solve::Divergence, None),
            PassKind::DensitySolve => self.record_solve(encoder, Solve::Density, None),
        }
    }

    /// Records a DFSPH solve: its start (begin, warm start, the starting residual) and then
    /// `iterations` iterations (default: the recorded count, max_iterations unless
    /// `DfsphCheck::Trimmed`, followed by the end check), each dispatch in its own compute pass,
    /// as every other pass records (one pass per solve gave the same results; its speed was not
    /// measured); iterations past convergence are empty indirect dispatches.
    fn record_solve(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        solve: Solve,
        iterations: Option<u32>,
    ) {
        let Some(d) = &self.dfsph else {
            return;
        };
        let args = &self.data.dfsph.as_ref().expect("dfsph buffers").dispatch;
        let label = solve.name();
        in_pass(encoder, label, |p| {
            d.check.record_in(p, solve, CheckStage::Begin)
        });
        in_pass(encoder, label, |p| d.warm_start.record_in(p, solve, args));
        if d.settings.warm_start > 0.0 {
            in_pass(encoder, label, |p| d.correct.record_in(p, solve, args));
        }
        in_pass(encoder, label, |p| d.source.record_in(p, solve, args));
        in_pass(encoder, label, |p| {
            d.check.record_in(p, solve, CheckStage::First)
        });
        match iterations {
            Some(count) => self.record_iterations(encoder, solve, count),
            None => {
                let count = d.recorded_iterations[solve as usize];
                self.record_iterations(encoder, solve, count);
                in_pass(encoder, label, |p| {
                    d.check.record_in(p, solve, CheckStage::End)
                });
            }
        }
    }

    /// Records `count` more iterations of the running solve.
    fn record_iterations(&self, encoder: &mut wgpu::CommandEncoder, solve: Solve, count: u32) {
        let Some(d) = &self.dfsph else {
            return;
        };
        let args = &self.data.dfsph.as_ref().expect("dfsph buffers").dispatch;
        let label = solve.name();
        for _ in 0..count {
            in_pass(encoder, label, |p| d.correct.record_in(p, solve, args));
            in_pass(encoder, label, |p| d.source.record_in(p, solve, args));
            in_pass(encoder, label, |p| {
                d.check.record_in(p, solve, CheckStage::Iteration)
            });
        }
    }

    /// The running DFSPH solve's state (a 32-byte read-back; waits for the GPU).
    fn read_solve_state(&self, ctx: &GpuContext) -> Result<DfsphLogHeader> {
        let log = &self.data.dfsph.as_ref().expect("dfsph buffers").log;
        let bytes = crate::gpu::read_buffer(
            &ctx.device,
            &ctx.queue,
            log,
            0,
            std::mem::size_of::<DfsphLogHeader>() as u64,
        )?;
        Ok(*bytemuck::from_bytes(&bytes))
    }

    /// One step with `DfsphCheck::Readback`: submits each solve `every` iterations at a time
    /// and reads its state back before recording more.
    fn step_with_readback(&self, ctx: &GpuContext, every: u32) {
        let max = self
            .dfsph
            .as_ref()
            .map(|d| d.settings.max_iterations)
            .unwrap_or(0);
        let every = every.max(1);
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        for pass in &self.plan.passes {
            let solve = match pass.kind {
                PassKind::DivergenceSolve => Solve::Divergence,
                PassKind::DensitySolve => Solve::Density,
                other => {
                    self.record_pass(&mut encoder, other);
                    continue;
                }
            };
            let mut recorded = every.min(max);
            self.record_solve(&mut encoder, solve, Some(recorded));
            loop {
                ctx.queue.submit([encoder.finish()]);
                encoder = ctx.device.create_command_encoder(&Default::default());
                // A failed read-back ends the solve early; the watchdog then judges the state.
                if recorded >= max || self.read_solve_state(ctx).map_or(true, |s| s.done != 0) {
                    break;
                }
                let more = every.min(max - recorded);
                self.record_iterations(&mut encoder, solve, more);
                recorded += more;
            }
        }
        ctx.queue.submit([encoder.finish()]);
    }

    /// Reads and clears the GPU's per-step DFSPH log (None for other solvers); the records stay
    /// available as `dfsph_frame_log` until the next read.
    pub fn read_dfsph_log(&mut self, ctx: &GpuContext) -> Result<Option<dfsph::DfsphSummary>> {
        let (Some(d), Some(buffers)) = (&mut self.dfsph, &self.data.dfsph) else {
            return Ok(None);
        };
        let bytes = read_buffer_as::<u8>(&ctx.device, &ctx.queue, &buffers.log)?;
        let header_len = std::mem::size_of::<DfsphLogHeader>();
        let header: DfsphLogHeader = *bytemuck::from_bytes(&bytes[..header_len]);
        let records: &[StepRecord] = bytemuck::cast_slice(&bytes[header_len..]);
        let kept = (header.recorded as usize).min(dfsph::LOG_CAPACITY);
        d.last_frame = DfsphFrameLog {
            steps: records[..kept].to_vec(),
            step_count: header.recorded,
            truncated: header.recorded as usize > dfsph::LOG_CAPACITY,
            not_converged_divergence: header.not_converged_divergence,
            not_converged_density: header.not_converged_density,
            cut_short: header.cut_short,
        };
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(&buffers.log, 0, None);
        ctx.queue.submit([encoder.finish()]);
        Ok(Some(d.last_frame.summary()))
    }

    /// DFSPH: the solver's settings as the GPU has them.
    pub fn dfsph_settings(&self) -> Option<DfsphSettings> {
        self.dfsph.as_ref().map(|d| d.settings)
    }

    /// DFSPH: alpha_i of the sorted particles from the last dfsph_factor pass.
    pub fn read_dfsph_factor(&self, ctx: &GpuContext) -> Result<Option<Vec<f32>>> {
        match &self.data.dfsph {
            Some(d) => Ok(Some(truncate(
                read_buffer_as(&ctx.device, &ctx.queue, &d.factor)?,
                self.particle_count(),
            ))),
            None => Ok(None),
        }
    }

    /// DFSPH: the per-step records of the frame last stepped to.
    pub fn dfsph_frame_log(&self) -> Option<&DfsphFrameLog> {
        self.dfsph.as_ref().map(|d| &d.last_frame)
    }

    fn record_planned(&self, encoder: &mut wgpu::CommandEncoder, which: impl Fn(PassKind) -> bool) {
        for pass in &self.plan.passes {
            if which(pass.kind) {
                self.record_pass(encoder, pass.kind);
            }
        }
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
            )
        });
    }

    /// Density, followed by the gradient correction matrices the pressure passes read when the
    /// scene corrects and the dummy wall particles' state when the walls are made of them.
    pub fn record_density(&self, encoder: &mut wgpu::CommandEncoder) {
        self.record_planned(encoder, |k| {
            matches!(
                k,
                PassKind::Density | PassKind::GradientCorrection | PassKind::WallPressure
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

    /// One time step: the plan's passes in order.
    pub fn record_step(&self, encoder: &mut wgpu::CommandEncoder) {
        self.record_planned(encoder, |_| true);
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

    /// Advances `steps` time steps (submitted in batches; returns without waiting, except for
    /// DFSPH with `DfsphCheck::Readback`, which waits on each solve). Records every DFSPH
    /// iteration: only `advance_to` trims them, since only it can redo a frame.
    pub fn step(&mut self, ctx: &GpuContext, steps: u32) {
        if let Some(d) = &mut self.dfsph {
            d.recorded_iterations = [d.settings.max_iterations; 2];
        }
        self.run_steps(ctx, steps);
    }

    fn run_steps(&mut self, ctx: &GpuContext, steps: u32) {
        self.update_damping(ctx);
        if let Some(DfsphCheck::Readback { every }) = self.dfsph.as_ref().map(|d| d.check_mode) {
            for _ in 0..steps {
                self.step_with_readback(ctx, every);
            }
            self.steps_done += steps as u64;
            return;
        }
        let mut left = steps;
        while left > 0 {
            let batch = left.min(STEPS_PER_SUBMIT);
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            for _ in 0..batch {
                self.record_step(&mut encoder);
            }
            ctx.queue.submit([encoder.finish()]);
            left -= batch;
        }
        self.steps_done += steps as u64;
    }

    /// Runs one recorded piece of work (a single stage, in tests) and waits for it.
    pub fn run_recorded(&self, ctx: &GpuContext, record: impl FnOnce(&mut wgpu::CommandEncoder)) {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        record(&mut encoder);
        ctx.queue.submit([encoder.finish()]);
        ctx.wait_idle();
    }

    /// The state between steps.
    pub fn read_particles(&self, ctx: &GpuContext) -> Result<Vec<Particle>> {
        read_buffer_as(&ctx.device, &ctx.queue, &self.data.particles)
            .map(|v| truncate(v, self.particle_count()))
    }

    /// The state as the last sort left it (with density and pressure after the density pass).
    pub fn read_sorted(&self, ctx: &GpuContext) -> Result<Vec<Particle>> {
        read_buffer_as(&ctx.device, &ctx.queue, &self.data.sorted)
            .map(|v| truncate(v, self.particle_count()))
    }

    pub fn read_cell_counts(&self, ctx: &GpuContext) -> Result<Vec<u32>> {
        read_buffer_as(&ctx.device, &ctx.queue, &self.data.cell_count)
            .map(|v| truncate(v, self.params.cell_count))
    }

    pub fn read_cell_starts(&self, ctx: &GpuContext) -> Result<Vec<u32>> {
        read_buffer_as(&ctx.device, &ctx.queue, &self.data.cell_start)
            .map(|v| truncate(v, self.params.cell_count))
    }

    /// The cell index the count pass gave each particle of the unsorted state.
    pub fn read_particle_cells(&self, ctx: &GpuContext) -> Result<Vec<u32>> {
        read_buffer_as(&ctx.device, &ctx.queue, &self.data.particle_cell)
            .map(|v| truncate(v, self.particle_count()))
    }

    /// Per-particle acceleration from the last forces pass (pressure + viscosity, no gravity).
    pub fn read_acceleration(&self, ctx: &GpuContext) -> Result<Vec<[f32; 4]>> {
        read_buffer_as(&ctx.device, &ctx.queue, &self.data.acceleration)
            .map(|v| truncate(v, self.particle_count()))
    }

    /// For each particle of `sorted`, the ids of its neighbours within h as the grid finds them
    /// (diagnostic: builds its pass and buffers on demand). Lists longer than `max` come back
    /// truncated, with their true length in the second vector.
    pub fn neighbour_lists(&self, ctx: &GpuContext, max: u32) -> Result<(Vec<Vec<u32>>, Vec<u32>)> {
        use crate::gpu::{Binding::*, Kernel};
        let device = &ctx.device;
        let n = self.particle_count() as u64;
        let buffer = |label, size: u64| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size.max(16),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        let counts = buffer("neighbour count", n * 4);
        let ids = buffer("neighbour ids", n * max as u64 * 4);
        let kernel = Kernel::new(
            device,
            "neighbour_list",
            &passes::neighbour_source(
                include_str!("../../shaders/neighbour_list.wgsl"),
                self.plan.specialisation,
            ),
            &[
                Uniform,
                StorageRead,
                StorageRead,
                StorageRead,
                StorageReadWrite,
                StorageReadWrite,
            ],
            &[("MAX_NEIGHBOURS", max as f64)],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &self.data.params,
                &self.data.sorted,
                &self.data.cell_start,
                &self.data.cell_count,
                &counts,
                &ids,
            ],
        );
        self.run_recorded(ctx, |e| {
            kernel.dispatch(
                e,
                &bind_group,
                self.particle_count(),
                crate::gpu::WORKGROUP_SIZE,
            )
        });
        let counts: Vec<u32> = truncate(
            read_buffer_as(device, &ctx.queue, &counts)?,
            self.particle_count(),
        );
        let ids: Vec<u32> = read_buffer_as(device, &ctx.queue, &ids)?;
        let lists = counts
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                let start = i * max as usize;
                ids[start..start + c.min(max) as usize].to_vec()
            })
            .collect();
        Ok((lists, counts))
    }

    /// Dummy-particle walls: each wall particle's state from the last wall_pressure pass, in
    /// the order of the boundary samples.
    pub fn read_wall_state(&self, ctx: &GpuContext) -> Result<Option<Vec<params::WallState>>> {
        match self
            .data
            .boundary
            .as_ref()
            .and_then(|b| b.wall_state.as_ref())
        {
            Some(b) => Ok(Some(read_buffer_as(&ctx.device, &ctx.queue, b)?)),
            None => Ok(None),
        }
    }

    /// Surface normals of the sorted particles (surface tension only).
    pub fn read_normals(&self, ctx: &GpuContext) -> Result<Option<Vec<[f32; 4]>>> {
        match &self.data.normals {
            Some(b) => Ok(Some(truncate(
                read_buffer_as(&ctx.device, &ctx.queue, b)?,
                self.particle_count(),
            ))),
            None => Ok(None),
        }
    }

    /// `[gradient_correction]`: the correction matrix L_i of each sorted particle from the last
    /// gradient_correction pass, as three columns (the fourth entry of each is padding).
    pub fn read_gradient_correction(&self, ctx: &GpuContext) -> Result<Option<Vec<[[f32; 4]; 3]>>> {
        match &self.data.correction {
            Some(b) => Ok(Some(truncate(
                read_buffer_as(&ctx.device, &ctx.queue, b)?,
                self.particle_count(),
            ))),
            None => Ok(None),
        }
    }

    /// The cell a position falls in, computed as the shaders do (the test oracle for the sort).
    pub fn cell_of(&self, position: [f32; 3]) -> u32 {
        let p = &self.params;
        let mut c = [0u32; 3];
        for axis in 0..3 {
            let f = ((position[axis] - p.domain_min[axis]) / p.cell_size).floor();
            let max = p.grid_dims[axis] as i64 - 1;
            c[axis] = (f as i64).clamp(0, max) as u32;
        }
        c[0] + p.grid_dims[0] * (c[1] + p.grid_dims[1] * c[2])
    }
}

/// One dispatch in its own compute pass.
fn in_pass(
    encoder: &mut wgpu::CommandEncoder,
    label: &'static str,
    record: impl FnOnce(&mut wgpu::ComputePass<'_>),
) {
    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
        label: Some(label),
        timestamp_writes: None,
    });
    record(&mut pass);
}

fn truncate<T>(mut v: Vec<T>, len: u32) -> Vec<T> {
    v.truncate(len as usize);
    v
}
