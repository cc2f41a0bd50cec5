//! Writers for every output a scene can ask for. Each file is written under a temporary name and
//! renamed into place, so a failed run never leaves a half-written file.

mod atomic;
pub mod gif;
pub mod ply;
pub mod png;
pub mod surface;
pub mod vtk;
mod vtu_encode;

pub(crate) use atomic::io_error;
pub use atomic::{
    check_replaceable, exit_removing_unfinished_files, is_partial_file_name, write_atomically,
    write_text, AtomicFile,
};

use crate::sim::params::Particle;

/// The particles ordered by id, so every frame's file lists them in the same order.
pub fn by_id(particles: &[Particle]) -> Vec<Particle> {
    let mut sorted = particles.to_vec();
    sorted.sort_by_key(|p| p.id);
    sorted
}
