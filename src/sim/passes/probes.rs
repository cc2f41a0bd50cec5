//! Probes: one workgroup samples the scene's pressure, density and velocity points, height
//! gauges and obstacle forces from the sorted state when a sample is due (`[probes]`).

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{correction_binding, neighbour_bindings, shaders};

pub struct Probes {
    pass: BoundKernel,
}

impl Probes {
    /// None unless the scene has probes.
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let probes = data.probes.as_ref()?;
        let mut entries = neighbour_bindings(data, StorageRead);
        entries.extend(correction_binding(data));
        if let Some(wall_state) = data.boundary.as_ref().and_then(|b| b.wall_state.as_ref()) {
            entries.push((Slot::WallState, StorageRead, wall_state));
        }
        if let Some(adaptive) = &data.adaptive {
            entries.push((Slot::Clock, StorageRead, &adaptive.clock));
        }
        entries.extend([
            (Slot::ProbeTable, Uniform, &probes.table),
            (Slot::ProbeState, StorageReadWrite, &probes.state),
            (Slot::ProbeRows, StorageReadWrite, &probes.rows),
        ]);
        let pass = BoundKernel::with_views(
            device,
            "probes",
            &shaders::probes(spec),
            &entries,
            &crate::sim::passes::boundary_views(data),
            &[("PRESSURE_FORM", spec.pressure_form as f64)],
        );
        Some(Self { pass })
    }

    /// One workgroup for all probes.
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        self.pass
            .kernel
            .dispatch(encoder, &self.pass.bind_group, 1, 1);
    }
}
