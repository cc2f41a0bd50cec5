//! DFSPH convergence on the GPU: begin a solve, then judge its residual after each iteration
//! and switch the remaining indirect dispatches off once it has converged.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::dfsph_constants;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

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
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let make = |solve, stage: CheckStage| {
            let mut entries = vec![
                (Slot::Params, Uniform, &data.params),
                (Slot::DfsphLog, StorageReadWrite, &dfsph.log),
                (Slot::DfsphSettings, Uniform, &dfsph.settings),
                (Slot::DfsphDispatch, StorageReadWrite, &dfsph.dispatch),
            ];
            if let Some(a) = &data.adaptive {
                entries.push((Slot::Clock, StorageRead, &a.clock));
            }
            let mut constants = dfsph_constants(spec, solve);
            constants.push(("STAGE", stage as u32 as f64));
            BoundKernel::with_views(
                device,
                "dfsph_check",
                &shaders::dfsph_check(spec),
                &entries,
                &crate::sim::passes::boundary_views(data),
                &constants,
            )
        };
        let stages = |solve| {
            [
                make(solve, CheckStage::Begin),
                make(solve, CheckStage::First),
                make(solve, CheckStage::Iteration),
                make(solve, CheckStage::End),
            ]
        };
        Some(Self {
            passes: [stages(Solve::Divergence), stages(Solve::Density)],
        })
    }

    pub fn record_in(&self, pass: &mut wgpu::ComputePass<'_>, solve: Solve, stage: CheckStage) {
        self.passes[solve as usize][stage as usize].dispatch_in(pass, (1, 1));
    }
}
