//! DFSPH convergence on the GPU: begin a solve, then judge its residual after each iteration
//! and switch the remaining indirect dispatches off once it has converged.

use crate::error::Result;
use crate::gpu::BoundKernel;
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::{self, dfsph_constants, shaders};

/// `STAGE` in dfsph_check.wgsl.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckStage {
    Begin = 0,
    /// The residual of the starting state (after the warm start).
    First = 1,
    /// The residual after one more iteration.
    Iteration = 2,
    /// After the last recorded iteration: counts a solve that has not finished.
    End = 3,
}

pub struct DfsphCheck {
    /// [solve][stage]
    passes: [[BoundKernel; 4]; 2],
}

impl DfsphCheck {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Result<Self> {
        let source = shaders::dfsph_check(spec);
        let make = |solve, stage: CheckStage| {
            let mut constants = dfsph_constants(spec, solve);
            constants.push(("STAGE", stage as u32 as f64));
            passes::kernel(device, data, "dfsph_check", &source, &constants)
        };
        let stages = |solve| -> Result<[BoundKernel; 4]> {
            Ok([
                make(solve, CheckStage::Begin)?,
                make(solve, CheckStage::First)?,
                make(solve, CheckStage::Iteration)?,
                make(solve, CheckStage::End)?,
            ])
        };
        Ok(Self {
            passes: [stages(Solve::Divergence)?, stages(Solve::Density)?],
        })
    }

    pub fn record_in(&self, pass: &mut wgpu::ComputePass<'_>, solve: Solve, stage: CheckStage) {
        self.passes[solve as usize][stage as usize].dispatch_in(pass, (1, 1));
    }
}
