//! Advancing in time: fixed and adaptive steps to each output frame (the GPU clock), the
//! DFSPH solver's trimmed frames, checkpoints, the watchdog's check and the settling phase.

use crate::error::{Error, Result};
use crate::gpu::{read_buffer_as, GpuContext};
use crate::sim::dfsph::DfsphCheck;
use crate::sim::{params, truncate, watchdog, FrameStats, Particle, Simulation, STEPS_PER_SUBMIT};
use std::time::{Duration, Instant};

/// The most steps an adaptive frame submits before it reads the clock back.
pub const MAX_ADAPTIVE_BATCH: u32 = 200;

/// How long a frame runs before a stop request gives it up rather than waiting for its end.
const LONG_FRAME_TIME: Duration = Duration::from_millis(250);

/// The longest a submission should take while a stop request may come, so that one is
/// answered within a second (two are in flight).
const SUBMISSION_TIME: Duration = Duration::from_millis(200);

impl Simulation {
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
        self.frame_started = Instant::now();
        let Some(solver) = self.dfsph.clone() else {
            return self.advance_frame(ctx, time);
        };
        let trimmed = solver.trimmed();
        if trimmed {
            self.checkpoint(ctx);
        }
        let mut stats = self.advance_frame(ctx, time)?;
        if trimmed && solver.prepare_redo_if_cut_short() {
            // Some solve needed more than was recorded: the same frame again, all recorded.
            self.restore_checkpoint(ctx);
            stats = self.advance_frame(ctx, time)?;
        }
        solver.trim_from_last_frame();
        Ok(stats)
    }

    /// Iterations recorded per step for the next frame's [divergence, density] solves.
    pub fn dfsph_recorded_iterations(&self) -> Option<[u32; 2]> {
        self.dfsph.as_ref().map(|d| d.recorded_iterations())
    }

    /// Frames redone with every iteration recorded (`DfsphCheck::Trimmed`).
    pub fn dfsph_redone_frames(&self) -> u32 {
        self.dfsph.as_ref().map_or(0, |d| d.redone_frames())
    }

    fn advance_frame(&mut self, ctx: &GpuContext, time: f64) -> Result<FrameStats> {
        let Some(mut clock) = self.clock else {
            let target = (time / self.params.dt as f64).round() as u64;
            let steps = target.saturating_sub(self.steps_done);
            self.run_steps(ctx, steps as u32)?;
            self.collect_probe_rows(ctx)?;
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
            let batch = ((remaining / estimate).ceil() as u32).clamp(1, MAX_ADAPTIVE_BATCH);
            self.run_steps(ctx, batch)?;
            clock = self.read_clock(ctx)?.expect("adaptive clock");
            if self.give_up_now() {
                return Err(Error::FrameGivenUp);
            }
            self.collect_probe_rows(ctx)?;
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
        if let Some(p) = &self.data.probes {
            encoder.copy_buffer_to_buffer(&p.state, 0, &p.saved_state, 0, p.state.size());
        }
        ctx.queue.submit([encoder.finish()]);
        self.saved = Some((self.steps_done, self.clock));
        self.probe_rows_at_checkpoint = self.probe_rows_pending.len();
    }

    /// Reads back the probe rows sampled since the last read, to be kept once the frame is
    /// accepted (`take_probe_rows`).
    fn collect_probe_rows(&mut self, ctx: &GpuContext) -> Result<()> {
        if let Some(p) = &self.data.probes {
            let rows = p.take_rows(ctx)?;
            self.probe_rows_pending.extend(rows);
        }
        Ok(())
    }

    /// The probe rows of the frames stepped since the last call (a frame redone from its
    /// checkpoint keeps only the rows of its last attempt).
    pub fn take_probe_rows(&mut self) -> Vec<crate::sim::probes::ProbeRow> {
        self.probe_rows_at_checkpoint = 0;
        std::mem::take(&mut self.probe_rows_pending)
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
        if let Some(p) = &self.data.probes {
            encoder.copy_buffer_to_buffer(&p.saved_state, 0, &p.state, 0, p.state.size());
        }
        ctx.queue.submit([encoder.finish()]);
        self.probe_rows_pending
            .truncate(self.probe_rows_at_checkpoint);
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
    /// check; `dt_max` is the largest step taken since the last check. Reads back 64 bytes.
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
        // The next report counts the next frame's guard events (and their lowest id).
        ctx.queue
            .write_buffer(&self.data.guard_events, 0, bytemuck::bytes_of(&[0u32; 2]));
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

    /// Advances `steps` time steps (submitted in batches; returns without waiting, except for
    /// DFSPH with `DfsphCheck::Readback`, which waits on each solve). Records every DFSPH
    /// iteration: only `advance_to` trims them, since only it can redo a frame.
    pub fn step(&mut self, ctx: &GpuContext, steps: u32) {
        if let Some(d) = &self.dfsph {
            d.record_all_iterations();
        }
        // Only a stop request fails run_steps, and only `stop_when` asks for one: whoever
        // steps by hand has not.
        let _ = self.run_steps(ctx, steps);
    }

    /// Has `run_steps` ask `requested` between submissions, and give a long frame up
    /// (`Error::FrameGivenUp`) when it says so.
    pub fn stop_when(&mut self, requested: fn() -> bool) {
        self.stop_requested = Some(requested);
    }

    /// A frame about to end is finished and kept; a long one is given up.
    fn give_up_now(&self) -> bool {
        self.frame_started.elapsed() > LONG_FRAME_TIME
            && self.stop_requested.is_some_and(|requested| requested())
    }

    fn run_steps(&mut self, ctx: &GpuContext, steps: u32) -> Result<()> {
        self.update_damping(ctx);
        if let Some(DfsphCheck::Readback { every }) = self.dfsph.as_ref().map(|d| d.check_mode) {
            for done in 0..steps {
                if self.give_up_now() {
                    self.steps_done += done as u64;
                    return Err(Error::FrameGivenUp);
                }
                self.step
                    .run_with_readback(ctx, &self.data, &self.params, every);
            }
            self.steps_done += steps as u64;
            return Ok(());
        }
        // While a stop may be requested, at most two submissions are in flight, each short
        // enough to end soon, and the request is asked between them. Results do not depend
        // on how steps are batched.
        let watch = self.stop_requested.is_some();
        let mut in_flight: Option<wgpu::SubmissionIndex> = None;
        let mut last_done = Instant::now();
        let mut left = steps;
        // The first step counts the particles into their cells itself (the state may have been
        // written or restored since the last integrate counted it); the others take the counts
        // the integrate before them left.
        let mut counted = false;
        while left > 0 {
            let batch = left.min(if watch {
                self.steps_per_submit
            } else {
                STEPS_PER_SUBMIT
            });
            let mut encoder = ctx.device.create_command_encoder(&Default::default());
            for _ in 0..batch {
                self.record_step(&mut encoder, counted);
                counted = true;
            }
            let submitted = ctx.queue.submit([encoder.finish()]);
            left -= batch;
            if watch {
                if let Some(previous) = in_flight.replace(submitted) {
                    let _ = ctx.device.poll(wgpu::PollType::Wait {
                        submission_index: Some(previous),
                        timeout: None,
                    });
                    let took = last_done.elapsed();
                    if took > SUBMISSION_TIME {
                        self.steps_per_submit = (self.steps_per_submit / 2).max(1);
                    } else if took < SUBMISSION_TIME / 4 {
                        self.steps_per_submit = (self.steps_per_submit * 2).min(STEPS_PER_SUBMIT);
                    }
                    last_done = Instant::now();
                }
                if left > 0 && self.give_up_now() {
                    self.steps_done += (steps - left) as u64;
                    return Err(Error::FrameGivenUp);
                }
            }
        }
        self.steps_done += steps as u64;
        Ok(())
    }
}
