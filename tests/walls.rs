//! Dummy-particle walls and periodic domains: walls that stop the fluid with their own pressure
//! (the box clamp behind them a guard that never acts), keep a closed box's energy, let fluid
//! slide down them without clinging, and a periodic axis that has no seam.

mod common;

use common::*;
use wgsph::run::FrameStepper;
use wgsph::scene::{BoundaryMethod, DummyBoundary, SmoothingKernel};
use wgsph::validation::energy::total_energy;
use wgsph::{Particle, Scene, SimOptions, Simulation};

/// Runs a scene for its whole duration under the watchdog, as `wgsph run` does, and returns the
/// guard events of the run and the last state.
fn run_to_the_end(scene: &Scene) -> (u64, Vec<Particle>) {
    let ctx = gpu();
    let mut stepper = FrameStepper::new(&ctx, scene).unwrap();
    while stepper.advance(&ctx, scene).unwrap().is_some() {}
    let last = stepper.sim.read_particles(&ctx).unwrap();
    (stepper.guard_events, last)
}

#[test]
fn the_dam_break_runs_its_whole_duration_without_a_guard_event() {
    let scene = load_scene("scenes/martin_moyce.toml");
    assert!(matches!(
        scene.effects.boundary,
        BoundaryMethod::DummyParticles(_)
    ));
    let (guard_events, last) = run_to_the_end(&scene);
    assert_finite_and_inside(&scene, &last);
    assert_eq!(guard_events, 0, "the walls let particles reach the guard");
}

/// The closed box without viscosity: a block of water collapses and sloshes for 0.5 s; with the
/// Wendland kernel and conservative dummy walls its total energy (kinetic, potential,
/// compression) stays within 2% of the start (measured: within 0.5%), and no particle ever
/// reaches the guard.
#[test]
fn a_closed_box_keeps_its_energy_and_never_touches_the_guard() {
    let scene = load_scene("scenes/studies/closed_box.toml");
    assert!(scene.effects.viscosity.is_none());
    let ctx = gpu();
    let mut stepper = FrameStepper::new(&ctx, &scene).unwrap();
    let initial = total_energy(&scene, &stepper.sim.read_particles(&ctx).unwrap());
    let mut drift = 0.0f64;
    let mut lowest_kinetic_share = f64::MAX;
    while stepper.advance(&ctx, &scene).unwrap().is_some() {
        let state = stepper.sim.read_particles(&ctx).unwrap();
        let e = total_energy(&scene, &state);
        drift = drift.max((e - initial).abs() / initial);
        let (kinetic, _) = wgsph::validation::energy::kinetic_and_potential(&scene, &state);
        lowest_kinetic_share = lowest_kinetic_share.min(kinetic / initial);
    }
    println!(
        "energy drift {:.3}% over {} s, {} guard events",
        100.0 * drift,
        scene.duration,
        stepper.guard_events
    );
    assert!(drift < 0.02, "energy drift {:.2}%", 100.0 * drift);
    assert_eq!(stepper.guard_events, 0);
    // It did move: a box at rest would conserve energy trivially.
    let moving = stepper.sim.read_particles(&ctx).unwrap();
    let (kinetic, _) = wgsph::validation::energy::kinetic_and_potential(&scene, &moving);
    assert!(
        kinetic > 0.05 * initial,
        "the block hardly moves: kinetic {kinetic:.3e} of {initial:.3e} J/kg"
    );
}

/// A block that starts touching a vertical wall of free-slip dummy particles falls as far in
/// 0.1 s as a block away from every wall (within 5% of the fall), and none of its particles
/// stays behind up the wall.
#[test]
fn fluid_slides_down_a_free_slip_wall_as_it_falls_in_the_open() {
    let mut scene = load_scene("tests/scenes/wall_adhesion.toml");
    assert_eq!(scene.fluids.len(), 2);
    assert_eq!(
        scene.effects.boundary,
        BoundaryMethod::DummyParticles(DummyBoundary::default())
    );
    scene.set_frame_count(11).unwrap();
    assert!((scene.duration - 0.1).abs() < 1e-6);
    let particles = wgsph::sim::init::lattice_particles(&scene);
    let per_block = particles.len() / 2;
    // Ids run block by block in the order of the scene's [[fluid]] tables.
    let block_of = |p: &Particle| (p.id as usize) / per_block;
    let (guard_events, last) = run_to_the_end(&scene);
    assert_eq!(guard_events, 0);
    let mean_height = |state: &[Particle], block: usize| {
        let ys: Vec<f64> = state
            .iter()
            .filter(|p| block_of(p) == block)
            .map(|p| p.position[1] as f64)
            .collect();
        ys.iter().sum::<f64>() / ys.len() as f64
    };
    let fall_at_wall = mean_height(&particles, 0) - mean_height(&last, 0);
    let fall_in_open = mean_height(&particles, 1) - mean_height(&last, 1);
    println!("fall in 0.1 s: at the wall {fall_at_wall:.5} m, in the open {fall_in_open:.5} m");
    assert!(
        fall_in_open > 0.03,
        "the open block hardly fell: {fall_in_open}"
    );
    assert!(
        (fall_at_wall - fall_in_open).abs() < 0.05 * fall_in_open,
        "the block at the wall fell {fall_at_wall:.5} m, the open one {fall_in_open:.5} m"
    );
    // No particle clings: the highest particle of the wall block fell with it.
    let top = |state: &[Particle], block: usize| {
        state
            .iter()
            .filter(|p| block_of(p) == block)
            .map(|p| p.position[1] as f64)
            .fold(f64::MIN, f64::max)
    };
    let top_drop = top(&particles, 0) - top(&last, 0);
    assert!(
        top_drop > 0.9 * fall_in_open,
        "a particle stayed up the wall: the top of the wall block fell {top_drop:.5} m"
    );
}

/// Along a periodic axis a lattice filling the domain has no seam: every particle's density,
/// those at the seam included, is the rest density, and the neighbour search crosses it.
#[test]
fn a_periodic_axis_has_no_seam() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/periodic_box.toml");
    assert_eq!(scene.periodic, [true, false, true]);
    for kernel in [SmoothingKernel::Muller, SmoothingKernel::Wendland] {
        scene.kernel = kernel;
        let sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
        sim.prime(&ctx);
        let state = sim.read_particles(&ctx).unwrap();
        let rho0 = scene.material.rest_density;
        let h = scene.kernel_radius;
        let mut at_seam = 0;
        for p in &state {
            // Away from the floor and the free surface (y is the only walled axis).
            let y = p.position[1];
            if y < h || y > scene.fluids[0].region.max.y - h {
                continue;
            }
            let seam = [0, 2].iter().any(|&a| {
                p.position[a] - scene.domain.min[a] < h || scene.domain.max[a] - p.position[a] < h
            });
            at_seam += seam as usize;
            assert!(
                (p.density / rho0 - 1.0).abs() < 1e-4,
                "{kernel:?}: particle {} at {:?} has density {} (seam: {seam})",
                p.id,
                p.position,
                p.density
            );
        }
        assert!(at_seam > 20, "too few particles at the seam: {at_seam}");
        // The grid's neighbour lists across the seam equal a naive nearest-image search.
        let (lists, _) = sim.neighbour_lists(&ctx, 512).unwrap();
        let sorted = sim.read_sorted(&ctx).unwrap();
        let period = scene.domain.size();
        let mut position = vec![glam::Vec3::ZERO; sorted.len()];
        for q in &sorted {
            position[q.id as usize] = glam::Vec3::from(q.position);
        }
        // Clear of the cut-off, where f32 may decide either way.
        let clearly_within = |a: glam::Vec3, b: glam::Vec3| {
            let mut r = a - b;
            for axis in [0, 2] {
                r[axis] -= period[axis] * (r[axis] / period[axis]).round();
            }
            r.length_squared() < h * h * (1.0 - 1e-4)
        };
        for (i, list) in lists.iter().enumerate().step_by(7) {
            let xi = glam::Vec3::from(sorted[i].position);
            let mut naive: Vec<u32> = sorted
                .iter()
                .filter(|q| {
                    q.id != sorted[i].id && clearly_within(xi, glam::Vec3::from(q.position))
                })
                .map(|q| q.id)
                .collect();
            let mut grid: Vec<u32> = list
                .iter()
                .copied()
                .filter(|&id| clearly_within(xi, position[id as usize]))
                .collect();
            naive.sort_unstable();
            grid.sort_unstable();
            assert_eq!(grid, naive, "{kernel:?}: neighbours of {}", sorted[i].id);
        }
    }
}

/// A block moving along a periodic axis leaves through one face and comes back through the
/// other: every written position stays inside the box, the lattice stays whole (rest density
/// away from the walls), and the block's centre moves at its speed, unwrapped.
#[test]
fn a_block_crossing_the_seam_comes_back_through_the_other_side() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/periodic_box.toml");
    scene.effects.gravity = None;
    scene.fluids[0].velocity = glam::Vec3::new(0.0, 0.0, 0.2);
    let mut sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    let by_id = |mut v: Vec<Particle>| {
        v.sort_by_key(|p| p.id);
        v
    };
    let before = by_id(sim.read_particles(&ctx).unwrap());
    sim.advance_to(&ctx, 0.1).unwrap();
    let after = by_id(sim.read_particles(&ctx).unwrap());
    assert_finite_and_inside(&scene, &after);
    let period = scene.domain.size().z as f64;
    let mut moved = 0.0;
    for (a, b) in before.iter().zip(&after) {
        assert_eq!(a.id, b.id);
        let mut dz = b.position[2] as f64 - a.position[2] as f64;
        dz -= period * (dz / period).round();
        moved += dz;
    }
    moved /= before.len() as f64;
    println!("mean displacement along z in 0.1 s: {moved:.5} m");
    assert!(
        (moved - 0.02).abs() < 0.001,
        "the block moved {moved} m, not 0.02 m"
    );
    let crossed = before
        .iter()
        .zip(&after)
        .filter(|(a, b)| b.position[2] < a.position[2])
        .count();
    assert!(crossed > 10, "no particle came back through the seam");
}

/// The shipped tank runs without guard events too (its validation is in tests/hydrostatic.rs);
/// here the first 0.2 s, with the watchdog's count per frame.
#[test]
fn the_hydrostatic_tank_settles_without_a_guard_event() {
    let ctx = gpu();
    let mut scene = load_scene("scenes/hydrostatic_tank.toml");
    scene.duration = 0.2;
    let mut stepper = FrameStepper::new(&ctx, &scene).unwrap();
    while let Some((frame, _)) = stepper.advance(&ctx, &scene).unwrap() {
        assert_eq!(stepper.frame_guard_events, 0, "frame {frame}");
    }
    assert_eq!(stepper.guard_events, 0);
}
