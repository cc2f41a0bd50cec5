//! wgsph: a headless weakly compressible SPH fluid simulator and renderer on wgpu.
//!
//! Data flow of one frame: scene -> (per step) grid_count -> scan -> reorder -> density ->
//! forces -> integrate -> (per output frame) render -> read-back -> PNG/GIF; state read-back ->
//! VTK/PLY. Writers never reach into the simulation; the simulation never knows about files.

pub mod bundled;
pub mod cli;
pub mod commands;
pub mod error;
pub mod export;
pub mod gpu;
pub mod measure;
pub mod plot;
pub mod reference;
pub mod render;
pub mod run;
pub mod scene;
pub mod sim;

pub use error::{Error, Result};
pub use gpu::GpuContext;
pub use scene::Scene;
pub use sim::{
    params::Particle, CellOrder, CellSize, DensityWalk, NeighbourSearch, SimOptions, Simulation,
};
