//! Surface tension step 1 (Akinci 2013): surface normals from the colour-field gradient.

use crate::gpu::{Binding, BoundKernel, Kernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;

pub struct SurfaceNormals {
    pass: BoundKernel,
}

impl SurfaceNormals {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let normals = data.normals.as_ref()?;
        let kernel = Kernel::new(
            device,
            "surface_normals",
            &shaders::surface_normals(spec),
            &[
                Uniform,
                StorageRead,
                StorageRead,
                StorageRead,
                StorageReadWrite,
            ],
            &[],
        );
        let bind_group = kernel.bind(
            device,
            &[
                &data.params,
                &data.sorted,
                &data.cell_start,
                &data.cell_count,
                normals,
            ],
        );
        Some(Self {
            pass: BoundKernel { kernel, bind_group },
        })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
