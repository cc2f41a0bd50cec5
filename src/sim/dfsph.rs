//! DFSPH (Bender & Koschier 2015) on the GPU: the host side of its passes. Two solves per step,
//! each a Jacobi iteration of `dfsph_source` (predicted compression and kappa, residual summed)
//! and `dfsph_correct` (the velocity correction), judged by `dfsph_check` on the GPU:
//!
//! - `DfsphCheck::OnGpu`: every iteration up to `max_iterations` is recorded up front as an
//!   indirect dispatch; once the residual is below the tolerance the check pass sets their
//!   workgroup counts to zero. No read-back at all; converged iterations cost empty dispatches.
//! - `DfsphCheck::Readback { every }`: `every` iterations are submitted at a time and the host
//!   reads the 32-byte solve state before recording more: fewer dispatches, one stall per chunk.
//! - `DfsphCheck::Trimmed` (the default): as `OnGpu`, but each frame records only twice the
//!   iterations the last frame's solves needed (plus four); an end check counts a solve that
//!   ran out, and `Simulation::advance_to` then redoes the frame from its checkpoint with all
//!   recorded. Same result as `OnGpu`, bit for bit, and faster where solves converge early
//!   (docs/benchmarks.md).
//!
//! Each finished solve writes its iterations and residual into a per-step log on the GPU, read
//! once per frame (`Simulation::read_dfsph_log`).

use bytemuck::{Pod, Zeroable};

use crate::gpu::dispatch_size;
use crate::gpu::WORKGROUP_SIZE;
use crate::scene::DfsphParams;

/// Steps the GPU log holds between two reads; must match `LOG_CAPACITY` in dfsph_common.wgsl.
pub const LOG_CAPACITY: usize = 4096;

/// The share of the last step's kappa a warm-started solve begins with.
pub const WARM_START_FACTOR: f32 = 0.5;

/// The two solves of a step, in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solve {
    /// The divergence-free solve on the velocities at the start of the step.
    Divergence = 0,
    /// The constant-density solve on the velocities after the non-pressure forces.
    Density = 1,
}

impl Solve {
    /// The label of this solve's compute passes of one stage, as GPU errors and profiles
    /// (`wgsph bench --profile`) name them.
    pub fn stage_label(self, stage: SolveStage) -> &'static str {
        use SolveStage::*;
        match (self, stage) {
            (Solve::Divergence, Check) => "divergence_solve: check",
            (Solve::Divergence, WarmStart) => "divergence_solve: warm start",
            (Solve::Divergence, WallsRestart) => "divergence_solve: walls' restart",
            (Solve::Divergence, Correct) => "divergence_solve: correct",
            (Solve::Divergence, Source) => "divergence_solve: source",
            (Solve::Divergence, Walls) => "divergence_solve: walls",
            (Solve::Density, Check) => "density_solve: check",
            (Solve::Density, WarmStart) => "density_solve: warm start",
            (Solve::Density, WallsRestart) => "density_solve: walls' restart",
            (Solve::Density, Correct) => "density_solve: correct",
            (Solve::Density, Source) => "density_solve: source",
            (Solve::Density, Walls) => "density_solve: walls",
        }
    }
}

/// The kinds of compute pass a solve records (each iteration: correct, source, walls, check).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStage {
    /// The convergence checks: begin, first, every iteration's and the end's.
    Check,
    WarmStart,
    /// The walls' stiffness reset at a solve's start (walls of their own pressure).
    WallsRestart,
    /// The velocity correction from the last kappa.
    Correct,
    /// The predicted compression or divergence and the new kappa.
    Source,
    /// The walls' own stiffness (walls of their own pressure).
    Walls,
}

/// How the host learns that a solve has converged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DfsphCheck {
    /// On the GPU only: iterations past convergence become empty indirect dispatches.
    OnGpu,
    /// Read the residual back after every `every` iterations.
    Readback { every: u32 },
    /// On the GPU, recording only about as many iterations as the last frame needed: twice
    /// its largest count plus four, at most max_iterations (`first_cap` for the first frame;
    /// 0: max_iterations). A frame in which a solve runs out of recorded iterations is redone
    /// from its start with all max_iterations recorded, so the result is `OnGpu`'s, bit for bit.
    Trimmed { first_cap: u32 },
}

/// `Trimmed` from max_iterations: `OnGpu`'s result, faster where solves converge early
/// (docs/benchmarks.md).
impl Default for DfsphCheck {
    fn default() -> Self {
        DfsphCheck::Trimmed { first_cap: 0 }
    }
}

impl DfsphCheck {
    /// Iterations recorded for the next frame's solves, from the largest count the last frame
    /// needed.
    pub fn trimmed_cap(last_largest: u32, max_iterations: u32) -> u32 {
        (2 * last_largest + 4).min(max_iterations)
    }
}

/// The solver's settings, laid out as WGSL's `DfsphSettings` (48 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct DfsphSettings {
    pub density_tolerance: f32,
    pub divergence_tolerance: f32,
    pub min_iterations: u32,
    pub max_iterations: u32,
    pub residual_scale: f32,
    pub warm_start: f32,
    pub dispatch_x: u32,
    pub dispatch_y: u32,
    /// 1 / c^2 of a compliant constant-density constraint (`DfsphParams::speed_of_sound`);
    /// 0: incompressible.
    pub compliance: f32,
    /// `COMPLIANT_RELAXATION` when compliant.
    pub relaxation: f32,
    /// The workgroups of the walls' own pass (`dfsph_walls`), while a solve runs.
    pub wall_dispatch_x: u32,
    pub wall_dispatch_y: u32,
}

/// The relaxation of the compliant (two-sided) constant-density iteration, as IISPH's
/// omega = 0.5: the compression-only iteration cannot overshoot (it only adds pressure), a
/// two-sided Jacobi iteration on this wide stencil can.
pub const COMPLIANT_RELAXATION: f32 = 0.5;

impl DfsphSettings {
    /// For `particles` fluid particles and `wall_particles` walls holding their own pressure.
    pub fn new(p: &DfsphParams, particles: u32, wall_particles: u32) -> Self {
        let (dispatch_x, dispatch_y) = dispatch_size(particles, WORKGROUP_SIZE);
        let (wall_dispatch_x, wall_dispatch_y) = dispatch_size(wall_particles, WORKGROUP_SIZE);
        Self {
            density_tolerance: p.density_tolerance,
            divergence_tolerance: p.divergence_tolerance,
            min_iterations: p.min_iterations,
            max_iterations: p.max_iterations,
            // Residuals are clamped to 1 per particle, so the fixed-point sum stays below 2^31.
            residual_scale: (2f64.powi(31) / particles.max(1) as f64).floor().max(1.0) as f32,
            // Half the last step's pressure: stale pressure decays instead of pushing on (a full
            // warm start re-applies it every step, and the clamped solves can never take it back:
            // two blocks colliding in zero gravity tripled their kinetic energy).
            warm_start: if p.warm_start { WARM_START_FACTOR } else { 0.0 },
            dispatch_x,
            dispatch_y,
            compliance: p.speed_of_sound.map_or(0.0, |c| 1.0 / (c * c)),
            relaxation: COMPLIANT_RELAXATION,
            wall_dispatch_x,
            wall_dispatch_y,
        }
    }
}

/// One step's solves, laid out as WGSL's `StepRecord`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, Pod, Zeroable, serde::Serialize)]
pub struct StepRecord {
    pub divergence_iterations: u32,
    /// Average max(D rho / Dt, 0) dt / rho0 when the divergence solve stopped.
    pub divergence_residual: f32,
    pub density_iterations: u32,
    /// Average max(rho* - rho0, 0) / rho0 when the constant-density solve stopped (compliant:
    /// the average |rho* - rho0 - p / c^2| / rho0 of the particles it constrains).
    pub density_residual: f32,
}

/// The head of WGSL's `DfsphLog`: the running solve's state and the log's counters.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct DfsphLogHeader {
    pub residual_sum: u32,
    pub iterations: u32,
    pub done: u32,
    pub residual: f32,
    pub recorded: u32,
    pub not_converged_divergence: u32,
    pub not_converged_density: u32,
    /// Solves that ran out of recorded iterations (`DfsphCheck::Trimmed`).
    pub cut_short: u32,
}

pub const LOG_BYTES: u64 = (std::mem::size_of::<DfsphLogHeader>()
    + LOG_CAPACITY * std::mem::size_of::<StepRecord>()) as u64;

/// What the solves of one output frame took.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DfsphFrameLog {
    /// One record per step, in order (at most `LOG_CAPACITY`; see `truncated`).
    pub steps: Vec<StepRecord>,
    /// Steps taken (recorded or not).
    pub step_count: u32,
    pub truncated: bool,
    /// Solves that stopped at max_iterations above their tolerance.
    pub not_converged_divergence: u32,
    pub not_converged_density: u32,
    /// Solves that ran out of recorded iterations (the frame is then redone).
    pub cut_short: u32,
}

/// One frame's solves in brief, for the run log.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct DfsphSummary {
    pub steps: u32,
    pub divergence_iterations_mean: f64,
    pub divergence_iterations_max: u32,
    pub divergence_residual_max: f32,
    pub density_iterations_mean: f64,
    pub density_iterations_max: u32,
    pub density_residual_max: f32,
    pub not_converged: u32,
}

impl DfsphFrameLog {
    pub fn summary(&self) -> DfsphSummary {
        let n = self.steps.len().max(1) as f64;
        let s = &self.steps;
        DfsphSummary {
            steps: self.step_count,
            divergence_iterations_mean: s
                .iter()
                .map(|r| r.divergence_iterations as f64)
                .sum::<f64>()
                / n,
            divergence_iterations_max: s.iter().map(|r| r.divergence_iterations).max().unwrap_or(0),
            divergence_residual_max: s.iter().map(|r| r.divergence_residual).fold(0.0, f32::max),
            density_iterations_mean: s.iter().map(|r| r.density_iterations as f64).sum::<f64>() / n,
            density_iterations_max: s.iter().map(|r| r.density_iterations).max().unwrap_or(0),
            density_residual_max: s.iter().map(|r| r.density_residual).fold(0.0, f32::max),
            not_converged: self.not_converged_divergence + self.not_converged_density,
        }
    }
}

impl std::fmt::Display for DfsphSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "dfsph: divergence {:.1} (max {}) iterations, residual <= {:.2e}; density {:.1} (max {}) iterations, residual <= {:.2e}",
            self.divergence_iterations_mean,
            self.divergence_iterations_max,
            self.divergence_residual_max,
            self.density_iterations_mean,
            self.density_iterations_max,
            self.density_residual_max
        )?;
        if self.not_converged > 0 {
            write!(
                f,
                "; {} solves stopped at max_iterations",
                self.not_converged
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_wgsl() {
        assert_eq!(std::mem::size_of::<DfsphSettings>(), 48);
        assert_eq!(std::mem::size_of::<StepRecord>(), 16);
        assert_eq!(std::mem::size_of::<DfsphLogHeader>(), 32);
    }
}
