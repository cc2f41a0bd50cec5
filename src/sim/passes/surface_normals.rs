//! Surface tension step 1 (Akinci 2013): surface normals from the colour-field gradient.

use crate::gpu::{Binding, BoundKernel};
use crate::sim::data::SimData;
use crate::sim::params::Specialisation;
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

pub struct SurfaceNormals {
    pass: BoundKernel,
}

impl SurfaceNormals {
    pub fn new(device: &wgpu::Device, data: &SimData, spec: Specialisation) -> Option<Self> {
        use Binding::*;
        let normals = data.normals.as_ref()?;
        let textures = &data.neighbour_textures;
        let pass = BoundKernel::with_views(
            device,
            "surface_normals",
            &shaders::surface_normals(spec),
            &[
                (Slot::Params, Uniform, &data.params),
                (Slot::Sorted, StorageRead, &data.sorted),
                (Slot::CellStart, StorageRead, &data.cell_start),
                (Slot::CellCount, StorageRead, &data.cell_count),
                (Slot::Normals, StorageReadWrite, normals),
            ],
            &[
                (Slot::NeighbourPositions, Texture, &textures.positions),
                (Slot::NeighbourPressures, Texture, &textures.pressures),
            ],
            &[],
        );
        Some(Self { pass })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, particles: u32) {
        self.pass.dispatch(encoder, particles);
    }
}
