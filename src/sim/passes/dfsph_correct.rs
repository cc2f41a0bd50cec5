//! DFSPH iteration, step 2: the velocity correction of the current kappa field.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::dfsph::Solve;
use crate::sim::params::Specialisation;
use crate::sim::passes::{boundary_bindings, dfsph_constants, dfsph_shader};

pub struct DfsphCorrect {
    passes: [BoundKernel; 2],
}

impl DfsphCorrect {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let dfsph = data.dfsph.as_ref()?;
        let make = |solve| {
            let mut entries = vec![
                (0, Uniform, &data.params),
                (1, StorageReadWrite, &data.sorted),
                (2, StorageRead, &data.cell_start),
                (3, StorageRead, &data.cell_count),
                (11, StorageRead, &dfsph.kappa),
            ];
            if let Some(a) = &data.adaptive {
                entries.push((4, StorageRead, &a.clock));
            }
            entries.extend(boundary_bindings(data));
            BoundKernel::new(
                device,
                "dfsph_correct",
                &dfsph_shader(include_str!("../../../shaders/dfsph_correct.wgsl"), spec),
                &entries,
                &dfsph_constants(spec, solve),
            )
        };
        Some(Self {
            passes: [make(Solve::Divergence), make(Solve::Density)],
        })
    }

    pub fn record_in(&self, pass: &mut wgpu::ComputePass<'_>, solve: Solve, args: &wgpu::Buffer) {
        self.passes[solve as usize].dispatch_indirect_in(pass, args);
    }
}
