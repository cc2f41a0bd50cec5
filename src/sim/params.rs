//! `#[repr(C)]` Pod mirrors of the WGSL structs in shaders/common.wgsl.

use bytemuck::{Pod, Zeroable};
use std::f64::consts::PI;

use crate::scene::{EquationOfState, Scene};

/// One particle, 48 bytes, laid out as WGSL's `Particle`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Particle {
    pub position: [f32; 3],
    /// Stable identity: the particle's index in the initial state, carried through every sort.
    pub id: u32,
    pub velocity: [f32; 3],
    pub density: f32,
    pub pressure: f32,
    pub _pad: [u32; 3],
}

impl Particle {
    pub fn new(id: u32, position: [f32; 3], velocity: [f32; 3]) -> Self {
        Self {
            position,
            id,
            velocity,
            density: 0.0,
            pressure: 0.0,
            _pad: [0; 3],
        }
    }

    pub fn speed(&self) -> f32 {
        glam::Vec3::from(self.velocity).length()
    }
}

/// The uniform grid the counting sort bins particles into; cells are one kernel radius wide.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    pub dims: [u32; 3],
}

impl Grid {
    pub fn for_scene(scene: &Scene) -> Self {
        let size = scene.domain.size() / scene.kernel_radius;
        let dims = [size.x, size.y, size.z].map(|s| (s.ceil() as u32).max(1));
        Self { dims }
    }

    pub fn cell_count(&self) -> u64 {
        self.dims.iter().map(|&d| d as u64).product()
    }
}

/// Simulation constants, laid out as WGSL's `SimParams` (128 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SimParams {
    pub domain_min: [f32; 3],
    pub particle_count: u32,
    pub domain_max: [f32; 3],
    pub cell_size: f32,
    pub grid_dims: [u32; 3],
    pub cell_count: u32,
    pub gravity: [f32; 3],
    pub dt: f32,
    pub h: f32,
    pub h2: f32,
    pub mass: f32,
    pub rest_density: f32,
    pub stiffness: f32,
    pub viscosity: f32,
    pub restitution: f32,
    pub wall_density_scale: f32,
    pub poly6_coef: f32,
    pub spiky_grad_coef: f32,
    pub visc_laplacian_coef: f32,
    pub wall_margin: f32,
    pub clamp_negative_pressure: u32,
    pub _pad: [u32; 3],
}

/// Kernel normalisations (Müller et al. 2003).
pub fn poly6_coef(h: f64) -> f64 {
    315.0 / (64.0 * PI * h.powi(9))
}
pub fn spiky_grad_coef(h: f64) -> f64 {
    45.0 / (PI * h.powi(6))
}
pub fn visc_laplacian_coef(h: f64) -> f64 {
    45.0 / (PI * h.powi(6))
}

impl SimParams {
    pub fn new(scene: &Scene, grid: Grid, particle_count: u32, mass: f32) -> Self {
        let h = scene.kernel_radius as f64;
        Self {
            domain_min: scene.domain.min.into(),
            particle_count,
            domain_max: scene.domain.max.into(),
            cell_size: scene.kernel_radius,
            grid_dims: grid.dims,
            cell_count: grid.cell_count() as u32,
            gravity: scene.gravity.into(),
            dt: scene.dt,
            h: scene.kernel_radius,
            h2: scene.kernel_radius * scene.kernel_radius,
            mass,
            rest_density: scene.material.rest_density,
            stiffness: scene.material.stiffness,
            viscosity: scene.material.viscosity,
            restitution: scene.boundary.restitution,
            wall_density_scale: scene.boundary.wall_density_scale.unwrap_or_else(|| {
                super::init::calibrated_wall_density_scale(scene.spacing as f64, h) as f32
            }),
            poly6_coef: poly6_coef(h) as f32,
            spiky_grad_coef: spiky_grad_coef(h) as f32,
            visc_laplacian_coef: visc_laplacian_coef(h) as f32,
            wall_margin: wall_margin(scene),
            clamp_negative_pressure: scene.material.clamp_negative_pressure as u32,
            _pad: [0; 3],
        }
    }

    /// The value of WGSL's `EOS` override constant.
    pub fn eos_constant(eos: EquationOfState) -> f64 {
        match eos {
            EquationOfState::Yan => 0.0,
            EquationOfState::IdealGas => 1.0,
        }
    }
}

/// Particle centres stay half a spacing inside each wall, so a rendered sphere touches the wall
/// and a lattice block filled from the wall starts at rest.
pub fn wall_margin(scene: &Scene) -> f32 {
    0.5 * scene.spacing
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_wgsl() {
        assert_eq!(std::mem::size_of::<Particle>(), 48);
        assert_eq!(std::mem::size_of::<SimParams>(), 128);
    }
}
