//! Dummy-particle walls and periodic domains: walls that stop the fluid with their own pressure
//! (the box clamp behind them a guard that never acts), keep a closed box's energy, let fluid
//! slide down them without clinging, and a periodic axis that has no seam.

mod common;

use common::*;
use wgsph::run::FrameStepper;
use wgsph::scene::{BoundaryMethod, DummyBoundary, SmoothingKernel};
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
    let run = energy_run(&scene);
    println!(
        "energy drift {:.3}% over {} s, {} guard events",
        100.0 * run.drift,
        scene.duration,
        run.guard_events
    );
    assert!(run.drift < 0.02, "energy drift {:.2}%", 100.0 * run.drift);
    assert_eq!(run.guard_events, 0);
    // It did move: a box at rest would conserve energy trivially.
    let (kinetic, initial) = (run.final_kinetic, run.initial);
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
    block_crosses_the_seam(load_scene("tests/scenes/periodic_box.toml"));
}

/// The same with DFSPH on lattice boundary particles: its solves hold velocities back only at
/// walls, not along the periodic axes.
#[test]
fn a_dfsph_block_crossing_the_seam_comes_back_through_the_other_side() {
    let path = scene_path("tests/scenes/periodic_box.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace(
            "method = \"tait\"\nspeed_of_sound = 20.0",
            "method = \"dfsph\"\ndensity_tolerance = 0.001\ndivergence_tolerance = 0.001",
        )
        .replace(
            "method = \"dummy_particles\"",
            "method = \"particles\"\nsampling = \"lattice\"",
        );
    let scene = Scene::from_toml(&text, &path).unwrap();
    assert!(matches!(
        scene.effects.pressure,
        wgsph::scene::PressureModel::Dfsph(_)
    ));
    block_crosses_the_seam(scene);
}

fn block_crosses_the_seam(mut scene: Scene) {
    let ctx = gpu();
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

/// The closed box without gravity or fluid, for particles placed by hand, and its speed of
/// sound.
fn empty_closed_box() -> (Scene, f32) {
    let mut scene = load_scene("scenes/studies/closed_box.toml");
    scene.effects.gravity = None;
    scene.fluids.clear();
    let c = scene
        .effects
        .pressure
        .speed_of_sound(scene.material.rest_density);
    (scene, c)
}

/// Lone drops (one particle each, at zero pressure: nothing but the contact holds them) thrown
/// at the floor at a fifth of the speed of sound, above a wall particle, between two and
/// midway between four (where the pair contact is weakest), and into a corner: the walls'
/// face contact turns each back before the face, with no guard event and none faster than it
/// came (within the explicit step's 5%).
#[test]
fn lone_drops_thrown_at_a_wall_bounce_off_before_its_face() {
    let (scene, c) = empty_closed_box();
    let s = scene.spacing;
    let speed = 0.2 * c;
    // In-plane offsets from a wall particle (the floor's lattice continues the fluid's: sites
    // at (i + 1/2) s), the drops over two kernel radii apart so they never meet, all of them
    // far from the side walls.
    let apart = 2.2 * scene.kernel_radius;
    let middle = (0.5 * scene.domain.max.z / s).floor() * s;
    let offsets = [[0.0, 0.0], [0.5, 0.0], [0.5, 0.5], [0.25, 0.4]];
    let mut drops: Vec<Particle> = offsets
        .iter()
        .enumerate()
        .map(|(k, [dx, dz])| {
            let x = (k as f32 * apart / s).round() * s + (1.5 + dx) * s;
            let z = middle + (0.5 + dz) * s;
            Particle::new(k as u32, [x, 2.5 * s, z], [0.0, -speed, 0.0])
        })
        .collect();
    // One into the corner of the floor, the back wall and the side wall, along the diagonal.
    let diagonal = -speed / 3f32.sqrt();
    drops.push(Particle::new(
        drops.len() as u32,
        [2.5 * s, 2.5 * s, 2.5 * s],
        [diagonal; 3],
    ));
    let ctx = gpu();
    let mut sim = Simulation::with_particles(&ctx, &scene, &drops, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    let mut guard_events = 0;
    let mut lowest = f32::MAX;
    let mut fastest = 0.0f32;
    for frame in 1..=4 {
        let stats = sim.advance_to(&ctx, frame as f64 * 0.01).unwrap();
        let health = sim.health(&ctx, stats.dt_max).unwrap();
        assert_eq!(health.problem(), None, "frame {frame}: {health:?}");
        guard_events += health.guard_events;
        let state = sim.read_particles(&ctx).unwrap();
        lowest = state
            .iter()
            .map(|p| p.position[1] - scene.domain.min.y)
            .fold(lowest, f32::min);
        for p in &state {
            let v = glam::Vec3::from(p.velocity).length();
            fastest = fastest.max(v);
            // An explicit step through a stiff contact is not exactly elastic: a bounce may
            // return a drop a little faster; 5% is the bound.
            assert!(
                v <= 1.05 * speed,
                "frame {frame}: drop {} left at {v:.3} m/s, thrown at {speed:.3}",
                p.id
            );
        }
    }
    let last = sim.read_particles(&ctx).unwrap();
    println!(
        "{} drops at {speed:.2} m/s: closest {:.3} spacings from the floor, fastest {:.2}% over the throw, {guard_events} guard events",
        last.len(),
        lowest / s,
        100.0 * (fastest / speed - 1.0)
    );
    assert_eq!(guard_events, 0, "a drop reached a wall face");
    assert!(lowest > 0.0);
    for p in &last {
        assert!(
            p.velocity[1] > 0.0,
            "drop {} did not bounce: v = {:?}",
            p.id,
            p.velocity
        );
    }
}

/// The watchdog names where the guard acted: two lone particles thrown at walls faster than
/// any contact holds (0.8 c) are stopped by the guard; the frame's report counts both and gives
/// the lower id, at its face.
#[test]
fn the_report_names_the_lowest_id_the_guard_moved_and_where_it_is() {
    let (scene, c) = empty_closed_box();
    let s = scene.spacing;
    let (min, max) = (scene.domain.min, scene.domain.max);
    let fast = 0.8 * c;
    let drops = vec![
        Particle::new(0, [0.5 * max.x, 0.5 * max.y, 0.5 * max.z], [0.0; 3]),
        Particle::new(
            1,
            [max.x - 1.5 * s, 0.5 * max.y, 0.5 * max.z],
            [fast, 0.0, 0.0],
        ),
        Particle::new(
            2,
            [0.3 * max.x, min.y + 1.5 * s, 0.5 * max.z],
            [0.0, -fast, 0.0],
        ),
    ];
    let ctx = gpu();
    let mut sim = Simulation::with_particles(&ctx, &scene, &drops, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    // Long enough for both to reach their walls, short enough that they are still there.
    let stats = sim.advance_to(&ctx, 0.002).unwrap();
    let health = sim.health(&ctx, stats.dt_max).unwrap();
    assert!(health.guard_events >= 2, "{health:?}");
    let lowest = health
        .lowest_guarded
        .expect("the report names a guarded particle");
    assert_eq!(lowest.id, 1);
    assert!(
        (lowest.position[0] - max.x).abs() < 0.5 * s,
        "particle 1 is at {:?}, the face at x = {}",
        lowest.position,
        max.x
    );
    // The next frame's report starts afresh.
    let stats = sim.advance_to(&ctx, 0.03).unwrap();
    let health = sim.health(&ctx, stats.dt_max).unwrap();
    if health.guard_events == 0 {
        assert_eq!(health.lowest_guarded, None);
    }
}

/// SPHERIC Test 2 (scenes/spheric_test2.toml, a dam break against a box on the floor) at twice
/// its spacing, its whole second: the box's walls and the tank's hold the surge and its splash
/// by themselves, with no guard event.
#[test]
fn the_dam_break_against_a_box_runs_its_second_without_a_guard_event() {
    let text = std::fs::read_to_string(scene_path("scenes/spheric_test2.toml")).unwrap();
    assert!(text.contains("\nspacing = 0.025\n"));
    let coarse = text.replace("\nspacing = 0.025\n", "\nspacing = 0.05\n");
    let dir = std::env::temp_dir().join(format!("wgsph_spheric_coarse_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("spheric_test2_coarse.toml");
    std::fs::write(&path, coarse).unwrap();
    let scene = Scene::load(&path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(scene.obstacles.len(), 1);
    assert!(matches!(
        scene.effects.boundary,
        BoundaryMethod::DummyParticles(_)
    ));
    let (guard_events, last) = run_to_the_end(&scene);
    assert_finite_and_inside(&scene, &last);
    // The surge did reach the box and beyond it.
    let past_the_box = last
        .iter()
        .filter(|p| p.position[0] > scene.obstacles[0].max.x)
        .count();
    println!(
        "{} particles, {past_the_box} past the box at the end, {guard_events} guard events",
        last.len()
    );
    assert!(past_the_box > 0, "the water never got past the box");
    assert_eq!(guard_events, 0, "the walls let particles reach the guard");
}

/// Martin & Moyce's column behind a gate two spacings thick (scenes/martin_moyce.toml with an
/// obstacle against the column's face), for 0.1 s: with the gate lifted at `lift_speed`.
fn column_behind_a_gate(lift_speed: f32) -> Scene {
    let text = std::fs::read_to_string(scene_path("scenes/martin_moyce.toml")).unwrap();
    assert!(text.contains("\nduration = 0.3\n") && text.contains("\n[material]\n"));
    let gated = text.replace("\nduration = 0.3\n", "\nduration = 0.1\n").replace(
        "\n[material]\n",
        &format!(
            "\n[[obstacle]]\nmin = [0.1, 0.0, 0.0]\nmax = [0.12, 0.25, 0.06]\nlift_speed = {lift_speed}\n\n[material]\n"
        ),
    );
    Scene::from_toml(&gated, &scene_path("scenes/martin_moyce.toml")).unwrap()
}

/// A gate holds the column while it stands (a wall as thin as the kernel radius, right at the
/// fluid's face, once made its wall particles' density zero and the run non-finite), and lets
/// it go once lifted: the surge passes under it, and neither run ever needs the guard.
#[test]
fn a_gate_holds_the_column_until_it_is_lifted() {
    let standing = column_behind_a_gate(0.0);
    let gate = standing.obstacles[0];
    assert!(!standing.has_lifted_obstacles());
    let (guard_events, last) = run_to_the_end(&standing);
    assert_finite_and_inside(&standing, &last);
    let past =
        |particles: &[Particle], x: f32| particles.iter().filter(|p| p.position[0] > x).count();
    assert_eq!(
        past(&last, gate.min.x),
        0,
        "fluid got into or through the standing gate"
    );
    assert_eq!(
        guard_events, 0,
        "the standing gate let particles reach the guard"
    );

    // Lifted at 2 m/s the gate's edge clears the column's top (0.2 m) at t = 0.1 s.
    let lifted = column_behind_a_gate(2.0);
    assert!(lifted.has_lifted_obstacles());
    let (guard_events, last) = run_to_the_end(&lifted);
    assert_finite_and_inside(&lifted, &last);
    let beyond = past(&last, gate.max.x);
    println!("{beyond} of {} particles past the lifted gate", last.len());
    assert!(beyond > 0, "no fluid passed under the lifted gate");
    assert_eq!(
        guard_events, 0,
        "the lifted gate let particles reach the guard"
    );
}
