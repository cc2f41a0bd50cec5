//! DFSPH: the non-pressure forces, gravity and damping advance the velocity before the
//! constant-density solve.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::boundary_bindings;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

pub struct DfsphPredict {
    pass: BoundKernel,
}

impl DfsphPredict {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        data.dfsph.as_ref()?;
        let mut entries = vec![
            (Slot::Params, Uniform, &data.params),
            (Slot::Sorted, StorageReadWrite, &data.sorted),
            (Slot::Acceleration, StorageRead, &data.acceleration),
        ];
        if let Some(a) = &data.adaptive {
            entries.push((Slot::Clock, StorageRead, &a.clock));
        }
        entries.extend(boundary_bindings(data));
        let source = shaders::dfsph_predict(spec);
        let pass = BoundKernel::with_views(
            device,
            "dfsph_predict",
            &source,
            &entries,
            &crate::sim::passes::boundary_views(data),
            &[
                ("GRAVITY", spec.gravity as u32 as f64),
                ("DAMPING", spec.damping as u32 as f64),
            ],
        );
        Some(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
