//! The DFSPH solver's host side: its two solves' recording (warm start, source, iterations and
//! checks), the trimmed recording that redoes a frame which ran out of iterations, and the
//! per-frame log. The step (`step.rs`) records a solve where the plan places it; this type
//! owns what the two solves share.

use std::cell::{Cell, RefCell};

use crate::error::{Error, Result};
use crate::gpu::profile::in_pass;
use crate::gpu::{read_buffer_as, GpuContext};
use crate::sim::data::SimData;
use crate::sim::dfsph::{
    DfsphCheck, DfsphFrameLog, DfsphLogHeader, DfsphSettings, DfsphSummary, Solve, SolveStage,
    StepRecord,
};
use crate::sim::params::Specialisation;
use crate::sim::passes::dfsph_check::{CheckStage, DfsphCheck as DfsphCheckPass};
use crate::sim::passes::{
    dfsph_correct::DfsphCorrect, dfsph_source::DfsphSource, dfsph_warm_start::DfsphWarmStart,
};

pub struct DfsphSolver {
    pub settings: DfsphSettings,
    pub check_mode: DfsphCheck,
    warm_start: DfsphWarmStart,
    source: DfsphSource,
    correct: DfsphCorrect,
    walls: Option<crate::sim::passes::dfsph_walls::DfsphWallSource>,
    check: DfsphCheckPass,
    /// The indirect dispatch arguments the checks zero once a solve has converged.
    dispatch: wgpu::Buffer,
    /// The per-step log on the GPU.
    log: wgpu::Buffer,
    /// The per-step records of the last frame, as read from the GPU log.
    last_frame: RefCell<DfsphFrameLog>,
    /// Iterations recorded per solve and step on the GPU ([divergence, density]):
    /// max_iterations, or fewer with `DfsphCheck::Trimmed`.
    recorded_iterations: Cell<[u32; 2]>,
    /// Frames redone because a solve ran out of recorded iterations.
    redone_frames: Cell<u32>,
}

impl DfsphSolver {
    pub fn new(
        device: &wgpu::Device,
        data: &SimData,
        spec: Specialisation,
        settings: DfsphSettings,
        check_mode: DfsphCheck,
    ) -> Result<Self> {
        let buffers = data
            .dfsph
            .as_ref()
            .ok_or_else(|| Error::missing_buffer("dfsph", "dfsph"))?;
        let cap = match check_mode {
            DfsphCheck::Trimmed { first_cap } if first_cap > 0 => {
                first_cap.min(settings.max_iterations)
            }
            _ => settings.max_iterations,
        };
        Ok(Self {
            settings,
            check_mode,
            warm_start: DfsphWarmStart::new(device, data, spec)?,
            source: DfsphSource::new(device, data, spec)?,
            correct: DfsphCorrect::new(device, data, spec)?,
            walls: crate::sim::passes::dfsph_walls::DfsphWallSource::new(device, data, spec)?,
            check: DfsphCheckPass::new(device, data, spec)?,
            dispatch: buffers.dispatch.clone(),
            log: buffers.log.clone(),
            last_frame: RefCell::new(DfsphFrameLog::default()),
            recorded_iterations: Cell::new([cap; 2]),
            redone_frames: Cell::new(0),
        })
    }

    /// Iterations recorded per step for the next frame's [divergence, density] solves.
    pub fn recorded_iterations(&self) -> [u32; 2] {
        self.recorded_iterations.get()
    }

    /// Records every iteration from now on (until a trimmed frame narrows it again).
    pub fn record_all_iterations(&self) {
        self.recorded_iterations
            .set([self.settings.max_iterations; 2]);
    }

    /// Frames redone with every iteration recorded (`DfsphCheck::Trimmed`).
    pub fn redone_frames(&self) -> u32 {
        self.redone_frames.get()
    }

    /// Takes up a resumed run's recording and redo count.
    pub fn resume_from(&self, recorded: [u32; 2], redone: u32) {
        self.recorded_iterations.set(recorded);
        self.redone_frames.set(redone);
    }

    /// The per-step records of the frame last read.
    pub fn last_frame(&self) -> DfsphFrameLog {
        self.last_frame.borrow().clone()
    }

    /// Whether this frame records fewer iterations than max_iterations (then it needs a
    /// checkpoint to be redone from).
    pub fn trimmed(&self) -> bool {
        matches!(self.check_mode, DfsphCheck::Trimmed { .. })
            && self.recorded_iterations.get() != [self.settings.max_iterations; 2]
    }

    /// After a trimmed frame: if a solve ran out of its recorded iterations, records every
    /// iteration from now on and counts the redo; returns whether the frame must be redone.
    pub fn prepare_redo_if_cut_short(&self) -> bool {
        if self.last_frame.borrow().cut_short == 0 {
            return false;
        }
        self.record_all_iterations();
        self.redone_frames.set(self.redone_frames.get() + 1);
        true
    }

    /// Trimmed recording: the next frame records twice what this frame's solves needed.
    pub fn trim_from_last_frame(&self) {
        if !matches!(self.check_mode, DfsphCheck::Trimmed { .. }) {
            return;
        }
        let max = self.settings.max_iterations;
        let frame = self.last_frame.borrow();
        let largest_divergence = frame.steps.iter().map(|r| r.divergence_iterations).max();
        let largest_density = frame.steps.iter().map(|r| r.density_iterations).max();
        if let (Some(div), Some(den)) = (largest_divergence, largest_density) {
            self.recorded_iterations.set([
                DfsphCheck::trimmed_cap(div, max),
                DfsphCheck::trimmed_cap(den, max),
            ]);
        }
    }

    /// Records a solve: its start (begin, warm start, the starting residual) and then
    /// `iterations` iterations (default: the recorded count, followed by the end check), each
    /// dispatch in its own compute pass, as every other pass records; iterations past
    /// convergence are empty indirect dispatches.
    pub fn record_solve(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        solve: Solve,
        iterations: Option<u32>,
    ) {
        let label = |stage| solve.stage_label(stage);
        let args = &self.dispatch;
        in_pass(encoder, label(SolveStage::Check), |p| {
            self.check.record_in(p, solve, CheckStage::Begin)
        });
        in_pass(encoder, label(SolveStage::WarmStart), |p| {
            self.warm_start.record_in(p, solve, args)
        });
        if let Some(walls) = &self.walls {
            in_pass(encoder, label(SolveStage::WallsRestart), |p| {
                walls.record_restart_in(p)
            });
        }
        if self.settings.warm_start > 0.0 {
            in_pass(encoder, label(SolveStage::Correct), |p| {
                self.correct.record_in(p, solve, args)
            });
        }
        in_pass(encoder, label(SolveStage::Source), |p| {
            self.source.record_in(p, solve, args)
        });
        self.record_walls(encoder, solve);
        in_pass(encoder, label(SolveStage::Check), |p| {
            self.check.record_in(p, solve, CheckStage::First)
        });
        match iterations {
            Some(count) => self.record_iterations(encoder, solve, count),
            None => {
                let count = self.recorded_iterations.get()[solve as usize];
                self.record_iterations(encoder, solve, count);
                in_pass(encoder, label(SolveStage::Check), |p| {
                    self.check.record_in(p, solve, CheckStage::End)
                });
            }
        }
    }

    /// Records `count` more iterations of the running solve.
    pub fn record_iterations(&self, encoder: &mut wgpu::CommandEncoder, solve: Solve, count: u32) {
        let label = |stage| solve.stage_label(stage);
        let args = &self.dispatch;
        for _ in 0..count {
            in_pass(encoder, label(SolveStage::Correct), |p| {
                self.correct.record_in(p, solve, args)
            });
            in_pass(encoder, label(SolveStage::Source), |p| {
                self.source.record_in(p, solve, args)
            });
            self.record_walls(encoder, solve);
            in_pass(encoder, label(SolveStage::Check), |p| {
                self.check.record_in(p, solve, CheckStage::Iteration)
            });
        }
    }

    /// The walls' stiffness for this iteration, when they hold their own pressure.
    fn record_walls(&self, encoder: &mut wgpu::CommandEncoder, solve: Solve) {
        if let Some(walls) = &self.walls {
            in_pass(encoder, solve.stage_label(SolveStage::Walls), |p| {
                walls.record_in(p, solve, &self.dispatch)
            });
        }
    }

    /// Records a solve `every` iterations at a time, submitting and reading its state back
    /// before recording more (`DfsphCheck::Readback`); leaves a fresh encoder in `encoder`.
    pub fn run_with_readback(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        solve: Solve,
        every: u32,
    ) {
        let max = self.settings.max_iterations;
        let every = every.max(1);
        let mut recorded = every.min(max);
        self.record_solve(encoder, solve, Some(recorded));
        loop {
            let full = std::mem::replace(
                encoder,
                ctx.device.create_command_encoder(&Default::default()),
            );
            ctx.queue.submit([full.finish()]);
            // A failed read-back ends the solve early; the watchdog then judges the state.
            if recorded >= max || self.read_solve_state(ctx).map_or(true, |s| s.done != 0) {
                break;
            }
            let more = every.min(max - recorded);
            self.record_iterations(encoder, solve, more);
            recorded += more;
        }
    }

    /// The running solve's state (a 32-byte read-back; waits for the GPU).
    fn read_solve_state(&self, ctx: &GpuContext) -> Result<DfsphLogHeader> {
        let bytes = crate::gpu::read_buffer(
            &ctx.device,
            &ctx.queue,
            &self.log,
            0,
            std::mem::size_of::<DfsphLogHeader>() as u64,
        )?;
        Ok(*bytemuck::from_bytes(&bytes))
    }

    /// Reads and clears the GPU's per-step log; the records stay available as `last_frame`
    /// until the next read.
    pub fn read_log(&self, ctx: &GpuContext) -> Result<DfsphSummary> {
        let bytes = read_buffer_as::<u8>(&ctx.device, &ctx.queue, &self.log)?;
        let header_len = std::mem::size_of::<DfsphLogHeader>();
        let header: DfsphLogHeader = *bytemuck::from_bytes(&bytes[..header_len]);
        let records: &[StepRecord] = bytemuck::cast_slice(&bytes[header_len..]);
        let kept = (header.recorded as usize).min(crate::sim::dfsph::LOG_CAPACITY);
        let frame = DfsphFrameLog {
            steps: records[..kept].to_vec(),
            step_count: header.recorded,
            truncated: header.recorded as usize > crate::sim::dfsph::LOG_CAPACITY,
            not_converged_divergence: header.not_converged_divergence,
            not_converged_density: header.not_converged_density,
            cut_short: header.cut_short,
        };
        let summary = frame.summary();
        *self.last_frame.borrow_mut() = frame;
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoder.clear_buffer(&self.log, 0, None);
        ctx.queue.submit([encoder.finish()]);
        Ok(summary)
    }
}
