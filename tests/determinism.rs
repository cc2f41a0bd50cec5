//! Two runs of one scene on one adapter give byte-identical PNG, GIF, VTK and PLY output: the
//! counting sort orders each cell by id, so every float sum is taken in the same order.

mod common;

use std::path::Path;
use std::process::Command;

use common::scene_path;

fn run_into(out: &Path) {
    let status = Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args([
            "run", "--quiet", "--frames", "6", "--size", "96x64", "--out",
        ])
        .arg(out)
        .arg(scene_path("scenes/dam_break.toml"))
        .status()
        .unwrap();
    assert!(status.success());
}

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.extend(files(&path));
        } else {
            out.push(path);
        }
    }
    out.sort();
    out
}

#[test]
fn two_runs_write_byte_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run_into(&a);
    run_into(&b);
    // run.json records wall times, which differ run to run; every output of the simulation
    // must not.
    let outputs = |dir: &Path| -> Vec<std::path::PathBuf> {
        files(dir)
            .into_iter()
            .filter(|f| f.file_name().is_none_or(|n| n != "run.json"))
            .collect()
    };
    assert!(a.join("run.json").exists());
    let files_a = outputs(&a);
    let files_b = outputs(&b);
    assert_eq!(files_a.len(), 6 * 3 + 2, "{files_a:?}");
    assert_eq!(files_a.len(), files_b.len());
    for (fa, fb) in files_a.iter().zip(&files_b) {
        assert_eq!(fa.strip_prefix(&a).unwrap(), fb.strip_prefix(&b).unwrap());
        let (bytes_a, bytes_b) = (std::fs::read(fa).unwrap(), std::fs::read(fb).unwrap());
        assert!(
            bytes_a == bytes_b,
            "{} differs between two runs",
            fa.strip_prefix(&a).unwrap().display()
        );
    }
    // The run really moved: the last frame's state differs from the first.
    let first = std::fs::read(a.join("ply/frame_00000.ply")).unwrap();
    let last = std::fs::read(a.join("ply/frame_00005.ply")).unwrap();
    assert_ne!(first, last);
}

/// `steps` steps of `scene` (its lattice, or `particles`) with density's lanes walking the
/// cells `walk`'s way; the unsorted state after.
fn state_after(
    scene: &wgsph::scene::Scene,
    particles: Option<&[wgsph::Particle]>,
    options: wgsph::SimOptions,
    steps: u32,
) -> Vec<wgsph::Particle> {
    let ctx = common::gpu();
    let mut sim = match particles {
        Some(p) => wgsph::Simulation::with_particles(&ctx, scene, p, options),
        None => wgsph::Simulation::new(&ctx, scene, options),
    }
    .unwrap();
    sim.step(&ctx, steps);
    sim.read_particles(&ctx).unwrap()
}

#[test]
fn density_walks_per_particle_and_shared_give_bit_identical_states() {
    use wgsph::{CellSize, DensityWalk, SimOptions};
    // The impulse boundary, dummy walls periodic along z (and along x and z), DFSPH with its own
    // iterations, half-radius cells, and a disordered cloud (groups that span rows of cells).
    let mut cloud_rng = common::Rng::new(7);
    let tiny = common::load_scene("tests/scenes/tiny.toml");
    let cloud = common::random_particles(&mut cloud_rng, 2000, [0.0; 3], [0.3, 0.2, 0.1]);
    type Case = (
        &'static str,
        wgsph::scene::Scene,
        Option<Vec<wgsph::Particle>>,
        CellSize,
    );
    let lattice =
        |name, path: &str, cell_size| -> Case { (name, common::load_scene(path), None, cell_size) };
    let cases = [
        lattice("dam break", "scenes/dam_break.toml", CellSize::KernelRadius),
        lattice(
            "martin moyce",
            "scenes/martin_moyce.toml",
            CellSize::KernelRadius,
        ),
        lattice(
            "periodic box",
            "tests/scenes/periodic_box.toml",
            CellSize::KernelRadius,
        ),
        lattice(
            "dfsph tank",
            "scenes/hydrostatic_tank_dfsph.toml",
            CellSize::KernelRadius,
        ),
        lattice(
            "half cells",
            "scenes/dam_break.toml",
            CellSize::HalfKernelRadius,
        ),
        ("cloud", tiny, Some(cloud), CellSize::KernelRadius),
    ];
    for (name, scene, particles, cell_size) in &cases {
        let with = |density_walk| SimOptions {
            density_walk,
            cell_size: *cell_size,
            ..Default::default()
        };
        let per_particle = state_after(
            scene,
            particles.as_deref(),
            with(DensityWalk::PerParticle),
            12,
        );
        let shared = state_after(scene, particles.as_deref(), with(DensityWalk::Shared), 12);
        assert_eq!(per_particle.len(), shared.len(), "{name}");
        let first_difference = per_particle
            .iter()
            .zip(&shared)
            .position(|(a, b)| bytemuck::bytes_of(a) != bytemuck::bytes_of(b));
        assert_eq!(first_difference, None, "{name}: the walks' states differ");
        let initial = match particles {
            Some(p) => p.clone(),
            None => state_after(scene, None, with(DensityWalk::PerParticle), 0),
        };
        assert_ne!(
            bytemuck::cast_slice::<_, u8>(&initial),
            bytemuck::cast_slice::<_, u8>(&shared),
            "{name}: the particles moved"
        );
    }
}
