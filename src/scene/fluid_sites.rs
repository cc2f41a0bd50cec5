//! The fluid blocks' lattice sites: where a scene's particles start.

use glam::Vec3;

use super::{solid, FluidBlock, Scene};

impl Scene {
    /// Lattice sites along each axis of `block` at the scene's spacing (at least one).
    fn lattice_dims(&self, block: &FluidBlock) -> [u64; 3] {
        let size = block.region.size();
        [size.x, size.y, size.z].map(|len| ((len / self.spacing + 1e-3).floor() as u64).max(1))
    }

    /// Every fluid lattice site the obstacles and solids leave, block by block in x-fastest
    /// order, with its block. A box block's first layer sits half a spacing inside its face
    /// (beside solids, the domain lattice's sites inside the box); a mesh block holds the
    /// domain lattice's sites inside its mesh.
    pub fn fluid_sites(&self) -> impl Iterator<Item = (Vec3, &FluidBlock)> + '_ {
        let s = self.spacing;
        self.fluids
            .iter()
            .flat_map(move |block| {
                let sites: Box<dyn Iterator<Item = Vec3>> = match &block.shape {
                    Some(shape) => Box::new(shape.sites(self, block.region)),
                    // Beside solids a box takes the domain lattice's sites too: the solids'
                    // wall particles continue that lattice, and a block on a lattice of its
                    // own could start a fraction of a spacing from them.
                    None if !self.solids.is_empty() => Box::new(
                        solid::lattice_sites(self, block.region, 0.0)
                            .map(|p| p.as_vec3())
                            .filter(move |&p| block.region.contains(p)),
                    ),
                    None => {
                        let [nx, ny, nz] = self.lattice_dims(block);
                        Box::new(
                            (0..nz)
                                .flat_map(move |k| {
                                    (0..ny).flat_map(move |j| (0..nx).map(move |i| [i, j, k]))
                                })
                                .map(move |[i, j, k]| {
                                    let site = Vec3::new(i as f32, j as f32, k as f32) + 0.5;
                                    block.region.min + site * s
                                }),
                        )
                    }
                };
                sites.map(move |p| (p, block))
            })
            .filter(move |(p, _)| !self.displaces_fluid(*p, 0.25 * s))
    }

    /// Fluid particles the blocks' lattices hold once obstacles have taken theirs; for box
    /// blocks without obstacles or solids, without walking the sites.
    pub fn fluid_particle_count(&self) -> u64 {
        let boxes_alone = self.obstacles.is_empty()
            && self.solids.is_empty()
            && self.fluids.iter().all(|b| b.shape.is_none());
        if boxes_alone {
            return self
                .fluids
                .iter()
                .map(|b| self.lattice_dims(b).iter().product::<u64>())
                .sum();
        }
        self.fluid_sites().count() as u64
    }
}
