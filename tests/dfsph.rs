//! DFSPH on the GPU against its f64 twin (src/reference/dfsph.rs), stage by stage on the same
//! input and then over a second, warm-started step, for both boundary methods; the two
//! convergence checks giving the same state; the per-step log; the scene's checks; and the tank
//! staying bounded. Solves run a fixed number of iterations in the stage comparisons
//! (min = max) so both sides do the same work: the GPU's residual is a fixed-point sum and may
//! stop one iteration apart from the exact one at the tolerance.

mod common;

use common::*;
use wgsph::reference::{RefParticle, ReferenceSolver};
use wgsph::scene::{BoundaryMethod, ImpulseBoundary, PressureModel};
use wgsph::sim::dfsph::DfsphCheck;
use wgsph::sim::plan::PassKind;
use wgsph::{Scene, SimOptions, Simulation};

fn dfsph_tank(impulse: bool, iterations: u32) -> Scene {
    let mut scene = load_scene("scenes/hydrostatic_tank_dfsph.toml");
    scene.adaptive = None;
    scene.effects.damping = None;
    if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
        d.min_iterations = iterations;
        d.max_iterations = iterations;
    }
    if impulse {
        scene.effects.boundary = BoundaryMethod::Impulse(ImpulseBoundary {
            restitution: 0.0,
            wall_density_scale: None,
        });
    }
    scene
}

/// The lattice with a random velocity field, so both solves have work to do.
fn stirred(sim: &Simulation, ctx: &wgsph::GpuContext, seed: u64) -> Vec<wgsph::Particle> {
    let mut rng = Rng::new(seed);
    let mut particles = sim.read_particles(ctx).unwrap();
    for p in &mut particles {
        p.velocity = [0, 1, 2].map(|_| rng.range(-0.1, 0.1));
    }
    particles
}

fn reference_for(
    scene: &Scene,
    sim: &Simulation,
    particles: &[wgsph::Particle],
) -> ReferenceSolver {
    let grid = wgsph::sim::params::Grid::for_scene(scene);
    let mut reference = ReferenceSolver::new(sim.params, sim.plan.specialisation, particles)
        .with_dfsph(sim.dfsph_settings().expect("a DFSPH scene"));
    if let Some(samples) = wgsph::sim::boundary::boundary_samples(scene, grid) {
        reference = reference.with_boundary(&samples);
    }
    reference
}

/// The reference's stages of a step before its constant-density solve (`dfsph_step`'s order,
/// without the divergence solve).
fn reference_up_to_the_density_solve(reference: &mut ReferenceSolver) {
    reference.sort();
    reference.density();
    reference.gradient_correction();
    reference.dfsph_factor();
    reference.forces();
    reference.dfsph_predict();
}

/// Largest |gpu - reference| velocity over the particles, relative to the largest reference speed.
fn velocity_error(gpu: &[wgsph::Particle], reference: &[RefParticle]) -> f64 {
    let scale = reference
        .iter()
        .map(|p| p.velocity.length())
        .fold(1e-12, f64::max);
    gpu.iter()
        .zip(reference)
        .map(|(g, r)| {
            assert_eq!(g.id, r.id, "sorted order differs");
            (RefParticle::from(g).velocity - r.velocity).length() / scale
        })
        .fold(0.0, f64::max)
}

/// `compliant`: the constant-density solve with this speed of sound (`speed_of_sound`);
/// `solved_walls`: the lattice samples hold their own pressure (`pressure = "solved"`).
fn stages_match(
    impulse: bool,
    compliant: Option<f32>,
    correction: Option<&str>,
    solved_walls: bool,
    papers_kernels: bool,
) {
    let ctx = gpu();
    let seed = Rng::seed_from_env();
    println!("seed {seed} (rerun with WGSPH_SEED={seed})");
    let mut scene = dfsph_tank(
        impulse,
        std::env::var("ITER")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(4),
    );
    if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
        d.speed_of_sound = compliant;
    }
    scene.effects.gradient_correction = correction.map(gradient_correction);
    if papers_kernels {
        scene.kernel = wgsph::scene::SmoothingKernel::Muller;
    }
    if let BoundaryMethod::Particles(b) = &mut scene.effects.boundary {
        b.pressure = if solved_walls {
            wgsph::scene::SamplePressure::Solved
        } else {
            wgsph::scene::SamplePressure::Mirrored
        };
    }
    let lattice = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    let particles = stirred(&lattice, &ctx, seed);
    let sim = Simulation::with_particles(&ctx, &scene, &particles, SimOptions::default()).unwrap();
    let mut reference = reference_for(&scene, &sim, &particles);
    let mut label = match (impulse, compliant, correction) {
        (true, _, _) => "impulse".to_string(),
        (false, None, _) => "particles".to_string(),
        (false, Some(_), None) => "particles, compliant".to_string(),
        (false, Some(_), Some(m)) => format!("particles, compliant, {m} gradient correction"),
    };
    if solved_walls {
        label.push_str(", walls with their own pressure");
    }
    if papers_kernels {
        label.push_str(", the paper's kernels");
    }

    sim.run_recorded(&ctx, |e| {
        sim.record_sort(e);
        sim.record_density(e);
        assert!(sim.record_pass(e, PassKind::DfsphFactor));
    });
    reference.sort();
    reference.density();
    reference.gradient_correction();
    reference.dfsph_factor();
    let factor = sim.read_dfsph_factor(&ctx).unwrap().unwrap();
    let worst = factor
        .iter()
        .zip(&reference.factor)
        .map(|(&g, &r)| (g as f64 - r).abs() / r.abs().max(1e-30))
        .fold(0.0, f64::max);
    println!("{label}: factor worst relative error {worst:.2e}");
    assert!(worst < 1e-4, "{label}: alpha off by {worst:e} (relative)");

    sim.run_recorded(&ctx, |e| {
        assert!(sim.record_pass(e, PassKind::DivergenceSolve))
    });
    reference.divergence_solve();
    let err = velocity_error(&sim.read_sorted(&ctx).unwrap(), &reference.sorted);
    println!(
        "{label}: after the divergence solve, worst velocity error {err:.2e} of the largest speed"
    );
    assert!(err < 1e-4, "{label}: divergence solve off by {err:e}");

    sim.run_recorded(&ctx, |e| {
        sim.record_forces(e);
        assert!(sim.record_pass(e, PassKind::DfsphPredict));
        assert!(sim.record_pass(e, PassKind::DensitySolve));
    });
    reference.forces();
    reference.dfsph_predict();
    reference.density_solve();
    let sorted = sim.read_sorted(&ctx).unwrap();
    let err = velocity_error(&sorted, &reference.sorted);
    println!(
        "{label}: after the density solve, worst velocity error {err:.2e} of the largest speed"
    );
    assert!(err < 1e-4, "{label}: density solve off by {err:e}");
    let p_scale = reference
        .sorted
        .iter()
        .map(|p| p.pressure)
        .fold(1e-12, f64::max);
    let p_err = sorted
        .iter()
        .zip(&reference.sorted)
        .map(|(g, r)| (g.pressure as f64 - r.pressure).abs() / p_scale)
        .fold(0.0, f64::max);
    println!("{label}: pressure rho kappa worst error {p_err:.2e} of the largest");
    assert!(p_err < 1e-4, "{label}: pressure off by {p_err:e}");
    assert!(p_scale > 0.0 && reference.last_step.density_iterations == 4);
    assert_eq!(
        reference.dfsph_walls.iter().any(|w| w.kappa_density > 0.0),
        solved_walls,
        "{label}: the walls' own pressure acts exactly when asked for"
    );

    sim.run_recorded(&ctx, |e| sim.record_integrate(e));
    reference.integrate();
    let moved = sim.read_particles(&ctx).unwrap();
    let worst = moved
        .iter()
        .zip(&reference.particles)
        .map(|(g, r)| (RefParticle::from(g).position - r.position).length())
        .fold(0.0, f64::max);
    println!("{label}: positions worst error {worst:.2e} m");
    assert!(worst < 1e-6 * scene.domain.size().max_element() as f64);

    // A second step: now both solves warm-start from the kappa sums the first one left. The
    // reference restarts from the GPU's state (kappa sums included), so the step is compared
    // on its own (carried on from its own first step, one seed in many gave 2.0e-3). Over 19
    // seeds: boundary particles 1.6e-5..2.7e-5; the impulse boundary 5e-6..6.8e-4, the worst a
    // corner particle on three guard planes that this step throws to 14 m/s (large cancelling
    // terms, float32). A warm start that differs in kind (skipped for the under-dense
    // particles, tried: 0.4-1.0) is off by far more.
    assert!(reference.sorted.iter().any(|p| p.kappa_density > 0.0));
    let mut reference = reference_for(&scene, &sim, &moved);
    assert!(reference.particles.iter().any(|p| p.kappa_density > 0.0));
    sim.run_recorded(&ctx, |e| {
        sim.record_sort(e);
        sim.record_density(e);
        assert!(sim.record_pass(e, PassKind::DfsphFactor));
        assert!(sim.record_pass(e, PassKind::DivergenceSolve));
        sim.record_forces(e);
        assert!(sim.record_pass(e, PassKind::DfsphPredict));
        assert!(sim.record_pass(e, PassKind::DensitySolve));
    });
    reference.sort();
    reference.density();
    reference.gradient_correction();
    reference.dfsph_factor();
    reference.divergence_solve();
    reference.forces();
    reference.dfsph_predict();
    reference.density_solve();
    let err = velocity_error(&sim.read_sorted(&ctx).unwrap(), &reference.sorted);
    println!(
        "{label}: second (warm-started) step, worst velocity error {err:.2e} of the largest speed"
    );
    let bound = if impulse { 2e-3 } else { 1e-4 };
    assert!(err < bound, "{label}: warm-started step off by {err:e}");
}

#[test]
fn dfsph_stages_match_the_reference_with_boundary_particles() {
    stages_match(false, None, None, false, false);
}

#[test]
fn dfsph_stages_match_the_reference_with_the_impulse_boundary() {
    stages_match(true, None, None, false, false);
}

#[test]
fn dfsph_stages_match_the_reference_with_a_compliant_density_solve() {
    stages_match(false, Some(24.0), None, false, false);
}

/// `[gradient_correction]`: the factor and both solves with the corrected pressure gradient,
/// each method.
#[test]
fn dfsph_stages_match_the_reference_with_particle_gradient_correction() {
    stages_match(false, Some(24.0), Some("particle"), false, false);
}

#[test]
fn dfsph_stages_match_the_reference_with_symmetric_gradient_correction() {
    stages_match(false, Some(24.0), Some("symmetric"), false, false);
}

/// Walls whose lattice samples hold their own pressure (`pressure = "solved"`): their density,
/// factor and stiffness in both solves, incompressible and compliant.
#[test]
fn dfsph_stages_match_the_reference_with_walls_of_their_own_pressure() {
    stages_match(false, None, None, true, false);
    stages_match(false, Some(24.0), Some("particle"), true, false);
}

/// The paper's kernels (poly6 density, spiky force gradient) instead of the scenes' Wendland.
#[test]
fn dfsph_stages_match_the_reference_with_the_papers_kernels() {
    stages_match(false, None, None, false, true);
    stages_match(false, Some(24.0), Some("particle"), true, true);
}

#[test]
fn the_density_solve_removes_the_predicted_compression() {
    // On the reference: a converged constant-density solve leaves the predicted average
    // compression under its tolerance, and the solve applies pressure where the fluid is
    // squeezed (gravity on the lattice).
    let ctx = gpu();
    let mut scene = dfsph_tank(false, 0);
    if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
        d.min_iterations = 2;
        d.max_iterations = 200;
        // Below the compression gravity's first step leaves.
        d.density_tolerance = 1e-4;
    }
    // On the mirrored samples, whose guard half a spacing in holds the bottom row, gravity's
    // first step squeezes the fluid above it.
    if let BoundaryMethod::Particles(b) = &mut scene.effects.boundary {
        b.pressure = wgsph::scene::SamplePressure::Mirrored;
    }
    let sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    let particles = sim.read_particles(&ctx).unwrap();
    let mut reference = reference_for(&scene, &sim, &particles);
    let tolerance = scene.effects.pressure.dfsph().unwrap().density_tolerance as f64;
    reference_up_to_the_density_solve(&mut reference);
    let rho0 = scene.material.rest_density as f64;
    let before: f64 = reference
        .dfsph_predicted_density()
        .iter()
        .map(|&r| (r - rho0).max(0.0) / rho0)
        .sum::<f64>()
        / particles.len() as f64;
    let (iterations, residual) = reference.density_solve();
    let after: f64 = reference
        .dfsph_predicted_density()
        .iter()
        .map(|&r| (r - rho0).max(0.0) / rho0)
        .sum::<f64>()
        / particles.len() as f64;
    println!("predicted compression {before:.2e} -> {after:.2e} in {iterations} iterations (residual {residual:.2e})");
    assert!(before > tolerance, "the test needs compression to remove");
    assert!(after <= tolerance * 1.0001 && iterations < 200);
    assert!(reference.sorted.iter().any(|p| p.pressure > 0.0));
    assert!(reference.sorted.iter().all(|p| p.pressure >= 0.0));
}

#[test]
fn the_compliant_density_solve_meets_its_constraint() {
    // On the reference, the lattice stirred (compressed here, stretched there): a converged
    // compliant solve leaves every particle either at rho* - rho0 = p / c^2 (on average within
    // the tolerance) or at zero pressure while not compressed, never at negative pressure.
    let ctx = gpu();
    let c = 24.0;
    let tolerance = 1e-6;
    let mut scene = dfsph_tank(false, 0);
    if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
        d.min_iterations = 2;
        d.max_iterations = 1000;
        d.density_tolerance = tolerance as f32;
        d.speed_of_sound = Some(c);
    }
    scene.dt = 0.001;
    let lattice = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    let particles = stirred(&lattice, &ctx, Rng::seed_from_env());
    let sim = Simulation::with_particles(&ctx, &scene, &particles, SimOptions::default()).unwrap();
    let mut reference = reference_for(&scene, &sim, &particles);
    reference_up_to_the_density_solve(&mut reference);
    let rho0 = scene.material.rest_density as f64;
    let c2 = (c as f64).powi(2);
    let spread = |predicted: &[f64]| {
        let lo = predicted
            .iter()
            .fold(f64::MAX, |a, &r| a.min(r / rho0 - 1.0));
        let hi = predicted
            .iter()
            .fold(f64::MIN, |a, &r| a.max(r / rho0 - 1.0));
        (lo, hi)
    };
    let before = spread(&reference.dfsph_predicted_density());
    let (iterations, residual) = reference.density_solve();
    let predicted = reference.dfsph_predicted_density();
    let (mut active, mut error_sum, mut worst_inactive) = (0, 0.0, f64::MIN);
    for (p, &rho) in reference.sorted.iter().zip(&predicted) {
        assert!(p.pressure >= 0.0, "negative pressure {}", p.pressure);
        let error = (rho - rho0 - p.pressure / c2) / rho0;
        if p.pressure > 0.0 {
            active += 1;
            error_sum += error.abs();
        } else {
            worst_inactive = worst_inactive.max(error);
        }
    }
    let n = reference.sorted.len();
    println!(
        "predicted rho*/rho0 - 1 {:.2e}..{:.2e} before; {iterations} iterations (residual \
         {residual:.2e}): {active} of {n} under pressure, average |rho* - rho0 - p/c^2| / rho0 \
         {:.2e}; at zero pressure the largest (rho* - rho0) / rho0 {worst_inactive:.2e}",
        before.0,
        before.1,
        error_sum / n as f64
    );
    assert!(
        before.0 < -1e-3 && before.1 > 1e-3,
        "the test needs both signs"
    );
    assert!(iterations < 1000, "did not converge");
    assert!(error_sum / n as f64 <= tolerance * 1.0001);
    assert!(
        worst_inactive <= 1e-4,
        "a particle at zero pressure stays compressed"
    );
    assert!(
        active > n / 10 && active < n,
        "{active} of {n} under pressure"
    );
}

fn run_steps(
    scene: &Scene,
    options: SimOptions,
    steps: u32,
) -> (Vec<wgsph::Particle>, wgsph::sim::dfsph::DfsphFrameLog) {
    let ctx = gpu();
    let mut sim = Simulation::new(&ctx, scene, options).unwrap();
    sim.prime(&ctx);
    sim.step(&ctx, steps);
    sim.read_dfsph_log(&ctx)
        .unwrap()
        .expect("a DFSPH run has a log");
    let log = sim.dfsph_frame_log().unwrap().clone();
    (sim.read_particles(&ctx).unwrap(), log)
}

#[test]
fn both_convergence_checks_give_the_same_state_and_log() {
    let mut scene = dfsph_tank(false, 0);
    if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
        d.min_iterations = 1;
        d.max_iterations = 400;
    }
    let steps = 6;
    let on_gpu_options = SimOptions {
        dfsph_check: DfsphCheck::OnGpu,
        ..Default::default()
    };
    let (on_gpu, gpu_log) = run_steps(&scene, on_gpu_options, steps);
    let (read_back, readback_log) = run_steps(
        &scene,
        SimOptions {
            dfsph_check: DfsphCheck::Readback { every: 4 },
            ..Default::default()
        },
        steps,
    );
    println!("on the GPU: {:?}", gpu_log.steps);
    assert_eq!(gpu_log.steps.len(), steps as usize);
    assert_eq!(gpu_log.step_count, steps);
    // The empty dispatches past convergence change nothing: bit for bit the same.
    assert_eq!(gpu_log, readback_log);
    assert_eq!(on_gpu, read_back);
    // Gravity compresses the lattice: the solves iterate, and stop on the tolerance.
    let d = scene.effects.pressure.dfsph().unwrap();
    for r in &gpu_log.steps {
        assert!(r.density_iterations >= 1 && r.density_iterations < d.max_iterations);
        assert!(r.density_residual <= d.density_tolerance);
        assert!(r.divergence_residual <= d.divergence_tolerance);
    }
    assert_eq!(
        gpu_log.not_converged_density + gpu_log.not_converged_divergence,
        0
    );
}

/// Three frames of three steps each, frame by frame, with the log of each frame.
fn run_frames(
    scene: &Scene,
    options: SimOptions,
) -> (
    Vec<wgsph::Particle>,
    Vec<wgsph::sim::dfsph::DfsphFrameLog>,
    Simulation,
) {
    let ctx = gpu();
    let mut sim = Simulation::new(&ctx, scene, options).unwrap();
    sim.prime(&ctx);
    let mut logs = Vec::new();
    for frame in 1..=3 {
        sim.advance_to(&ctx, frame as f64 / scene.frame_rate as f64)
            .unwrap();
        logs.push(sim.dfsph_frame_log().unwrap().clone());
    }
    (sim.read_particles(&ctx).unwrap(), logs, sim)
}

#[test]
fn trimmed_recording_redoes_a_frame_that_runs_out_and_matches_full_recording() {
    let mut scene = dfsph_tank(false, 0);
    if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
        d.min_iterations = 1;
        d.max_iterations = 400;
    }
    scene.frame_rate = 1.0 / (3.0 * scene.dt);
    let (full, full_logs, _) = run_frames(
        &scene,
        SimOptions {
            dfsph_check: DfsphCheck::OnGpu,
            ..Default::default()
        },
    );
    // One recorded iteration cannot hold the first frame's solves: that frame is redone.
    let (trimmed, trimmed_logs, sim) = run_frames(
        &scene,
        SimOptions {
            dfsph_check: DfsphCheck::Trimmed { first_cap: 1 },
            ..Default::default()
        },
    );
    for (f, t) in full_logs.iter().zip(&trimmed_logs) {
        println!("full {:?}\ntrimmed {:?}", f.steps, t.steps);
        assert_eq!(f.cut_short, 0);
        assert_eq!(
            t.cut_short, 0,
            "a redone frame keeps only the full recording's log"
        );
    }
    assert_eq!(full_logs, trimmed_logs);
    assert_eq!(full, trimmed, "bit for bit the state of the full recording");
    assert!(sim.dfsph_redone_frames() >= 1);
    // After the frames, the recording follows what the solves needed, not max_iterations.
    let [div, den] = sim.dfsph_recorded_iterations().unwrap();
    let largest = trimmed_logs[2]
        .steps
        .iter()
        .map(|r| r.density_iterations)
        .max()
        .unwrap();
    assert_eq!(den, DfsphCheck::trimmed_cap(largest, 400));
    assert!(div < 400 && den < 400, "recorded {div} and {den} of 400");
}

#[test]
fn a_solve_that_cannot_converge_is_counted() {
    let mut scene = dfsph_tank(false, 0);
    if let PressureModel::Dfsph(d) = &mut scene.effects.pressure {
        d.density_tolerance = 1e-9;
        d.min_iterations = 0;
        d.max_iterations = 2;
    }
    let (_, log) = run_steps(&scene, SimOptions::default(), 3);
    println!("{:?}", log);
    assert_eq!(log.not_converged_density, 3);
    assert!(log
        .steps
        .iter()
        .all(|r| r.density_iterations == 2 && r.density_residual > 1e-9));
}

#[test]
fn dfsph_scene_errors_name_the_field() {
    let base = std::fs::read_to_string(scene_path("scenes/hydrostatic_tank_dfsph.toml")).unwrap();
    for (from, to, field) in [
        (
            "density_tolerance = 0.0005",
            "density_tolerance = -1.0",
            "pressure.density_tolerance",
        ),
        (
            "max_iterations = 200",
            "max_iterations = 0",
            "pressure.max_iterations",
        ),
        (
            "max_iterations = 200",
            "min_iterations = 5\nmax_iterations = 3",
            "pressure.min_iterations",
        ),
        ("speed_of_sound = 24.0", "", "viscosity.speed_of_sound"),
        (
            "density_tolerance = 0.0005",
            "density_tolerance = 0.0005\nspeed_of_sound = 0.0",
            "pressure.speed_of_sound",
        ),
        (
            "density_tolerance = 0.0005",
            "density_tolerance = 0.0005\nstiffness = 3.0",
            "pressure",
        ),
        (
            "[gravity]",
            "[gradient_correction]\nmethod = \"symmetric\"\nmin_determinant = 1.5\n\n[gravity]",
            "gradient_correction.min_determinant",
        ),
        (
            "[gravity]",
            "[gradient_correction]\nmethod = \"shepard\"\n\n[gravity]",
            "gradient_correction",
        ),
        // Wider kernels than 2 spacings make the Jacobi solves diverge.
        (
            "spacing = 0.0125",
            "spacing = 0.0125\nkernel_radius_factor = 2.5",
            "particles.kernel_radius_factor",
        ),
        (
            "spacing = 0.0125",
            "spacing = 0.0125\nkernel_radius = 0.03",
            "particles.kernel_radius",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let err = Scene::from_toml(&text, std::path::Path::new("bad.toml"))
            .unwrap_err()
            .to_string();
        println!("{err}");
        assert!(err.contains("bad.toml") && err.contains(field), "{err}");
    }
}

#[test]
fn dfsph_rejects_the_all_pairs_ablation() {
    let ctx = gpu();
    let scene = dfsph_tank(false, 2);
    let err = Simulation::new(&ctx, &scene, wgsph::NeighbourSearch::AllPairs)
        .err()
        .expect("an error");
    assert!(err.to_string().contains("grid"), "{err}");
}

#[test]
fn the_run_log_and_run_json_carry_each_steps_iterations() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tank");
    let scene = scene_path("scenes/hydrostatic_tank_dfsph.toml");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "2",
        "--outputs",
        "vtk",
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    assert!(
        stderr.contains("frame 1:") && stderr.contains("dfsph: divergence"),
        "{stderr}"
    );
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["pressure_model"], "dfsph");
    // Frames redone with every iteration recorded are counted (the count depends on the run).
    assert!(record["dfsph_redone_frames"].as_u64().is_some(), "{record}");
    assert!(
        String::from_utf8_lossy(&result.stdout).contains("frames redone with every iteration"),
        "{}",
        String::from_utf8_lossy(&result.stdout)
    );
    let frames = record["frame_log"].as_array().unwrap();
    let steps = frames[1]["dfsph_steps"].as_array().unwrap();
    assert_eq!(steps.len() as u64, frames[1]["steps"].as_u64().unwrap());
    // A step either converged or used every iteration and was counted (the first step, which
    // builds the hydrostatic pressure from nothing, may take more than max_iterations).
    let mut stopped = 0;
    for step in steps {
        let iterations = step["density_iterations"].as_u64().unwrap();
        assert!(iterations >= 2, "{step}");
        if step["density_residual"].as_f64().unwrap() > 0.0005 + 1e-9 {
            assert_eq!(iterations, 100, "{step}");
            stopped += 1;
        }
    }
    assert!(stopped <= 1, "{stopped} solves stopped at max_iterations");
    assert_eq!(
        frames[1]["dfsph"]["not_converged"].as_u64().unwrap(),
        stopped
    );
    assert!(
        frames[1]["dfsph"]["density_iterations_mean"]
            .as_f64()
            .unwrap()
            >= 2.0
    );
}

/// The DFSPH tank (walls sampled on the fluid lattice) stays bounded through its settling phase
/// and beyond: compression held, no gap or pile-up at the walls, no jets, the pressure carrying
/// the weight; and once the settling damping ends it stands at rest with an even interior, as
/// the Tait tank must (tests/hydrostatic.rs). Its slope bound is wider: the incompressible
/// solve's pressure is noisy frame by frame (docs/validation.md, "DFSPH"). With the paper's
/// kernels it kept moving (rms speed past the rest bound, interior density 2% off); with the
/// surface-sampled walls it blew up (non-finite after 0.2 s, speeds up to 0.6 m/s).
#[test]
fn the_dfsph_tank_stays_bounded() {
    use wgsph::measure::validation::HydrostaticState;
    let ctx = gpu();
    let scene = load_scene("scenes/hydrostatic_tank_dfsph.toml");
    assert!(matches!(
        scene.effects.boundary,
        BoundaryMethod::Particles(p) if p.sampling == wgsph::scene::BoundarySampling::Lattice
    ));
    let depth = scene.fluids[0].region.size().y as f64;
    let wave_speed = (2.0 * scene.effects.gravity_vector().length() as f64 * depth).sqrt();
    let mut sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    let mut slopes = Vec::new();
    for frame in 1..=12 {
        let t = frame as f64 * 0.05;
        let stats = sim.advance_to(&ctx, t).unwrap();
        let particles = sim.read_particles(&ctx).unwrap();
        assert_finite_and_inside(&scene, &particles);
        let state = HydrostaticState::measure(&scene, &particles);
        println!("t = {t:.2}: {state}");
        let dfsph = stats.dfsph.expect("a DFSPH frame");
        assert!(dfsph.not_converged <= 1, "t = {t}: {dfsph:?}");
        let densest = particles.iter().map(|p| p.density).fold(0.0, f32::max) / 1000.0;
        assert!(densest < 1.02, "t = {t}: compressed to {densest} rho0");
        let (lo, hi) = state.wall_layer_density;
        assert!(lo > 0.96 && hi < 1.04, "t = {t}: wall layer {lo}..{hi}");
        if t >= 0.2 - 1e-9 {
            assert!(
                state.max_speed < 0.3,
                "t = {t}: a jet at {} m/s",
                state.max_speed
            );
            slopes.push(state.slope_ratio);
        }
        let settled = scene.effects.damping.map_or(0.0, |d| d.until as f64);
        if t > settled + 1e-9 {
            assert!(
                state.interior_density_deviation < 0.01,
                "t = {t}: interior density off by more than 1%: {state}"
            );
            let rms_speed = (2.0 * state.kinetic_energy).sqrt();
            assert!(
                rms_speed < 0.01 * wave_speed,
                "t = {t}: not at rest, rms speed {rms_speed:.4} m/s: {state}"
            );
        }
    }
    let slope = slopes.iter().sum::<f64>() / slopes.len() as f64;
    assert!(
        (slope - 1.0).abs() < 0.1,
        "mean pressure slope {slope} x rho0 g"
    );
}

/// `particles` squeezed to `share` of their spacing towards the domain's lowest corner.
fn squeezed(
    scene: &Scene,
    mut particles: Vec<wgsph::Particle>,
    share: f32,
) -> Vec<wgsph::Particle> {
    let origin = [scene.domain.min.x, scene.domain.min.y, scene.domain.min.z];
    for p in &mut particles {
        for (x, o) in p.position.iter_mut().zip(origin) {
            *x = o + share * (*x - o);
        }
    }
    particles
}

/// One step's sort, density, factor and divergence solve from `particles` on the GPU and in the
/// reference, which walks every neighbour; asserts they agree and returns both for the stages
/// after.
fn divergence_solve_matches(
    ctx: &wgsph::GpuContext,
    scene: &Scene,
    particles: &[wgsph::Particle],
    label: &str,
) -> (Simulation, ReferenceSolver) {
    let sim = Simulation::with_particles(ctx, scene, particles, SimOptions::default()).unwrap();
    let mut reference = reference_for(scene, &sim, particles);
    sim.run_recorded(ctx, |e| {
        sim.record_sort(e);
        sim.record_density(e);
        assert!(sim.record_pass(e, PassKind::DfsphFactor));
        assert!(sim.record_pass(e, PassKind::DivergenceSolve));
    });
    reference.sort();
    reference.density();
    reference.gradient_correction();
    reference.dfsph_factor();
    reference.divergence_solve();
    let err = velocity_error(&sim.read_sorted(ctx).unwrap(), &reference.sorted);
    println!("{label}: after the divergence solve, worst velocity error {err:.2e}");
    assert!(err < 1e-4, "{label}: divergence solve off by {err:e}");
    (sim, reference)
}

/// The solves read each particle's fluid neighbours from the list the density pass makes; a
/// particle with more than the list holds is walked through the grid instead. A tank squeezed
/// to 0.8 of its spacing (about twice the neighbours) has both kinds, and the divergence solve
/// still matches the reference, which walks every neighbour.
#[test]
fn particles_with_more_neighbours_than_the_list_holds_are_walked() {
    let ctx = gpu();
    let scene = dfsph_tank(false, 4);
    let lattice = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    let particles = squeezed(&scene, stirred(&lattice, &ctx, 7), 0.8);
    let h2 = (scene.kernel_radius as f64).powi(2);
    let neighbours: Vec<usize> = particles
        .iter()
        .map(|p| {
            particles
                .iter()
                .filter(|q| {
                    q.id != p.id
                        && (0..3)
                            .map(|a| (p.position[a] as f64 - q.position[a] as f64).powi(2))
                            .sum::<f64>()
                            < h2
                })
                .count()
        })
        .collect();
    let capacity = wgsph::sim::layout::STEP_NEIGHBOUR_CAPACITY as usize;
    let over = neighbours.iter().filter(|&&n| n > capacity).count();
    println!(
        "{over} of {} particles have more than {capacity} neighbours (most: {})",
        particles.len(),
        neighbours.iter().max().unwrap()
    );
    assert!(
        over > 0 && over < particles.len(),
        "the test needs both kinds"
    );

    divergence_solve_matches(&ctx, &scene, &particles, "squeezed tank");
}

/// With walls of their own pressure, dfsph_factor's passes also list each wall particle's fluid
/// neighbours and each fluid particle's wall neighbours once a step, and the solves' iterations
/// read those lists; one with more than a list holds is walked instead. A kernel three spacings
/// wide (three layers of wall samples) and the fluid squeezed to 0.8 of its spacing towards a
/// corner give some of each kind on both lists, and both solves still match the reference,
/// which walks every neighbour.
#[test]
fn walls_with_more_neighbours_than_their_lists_hold_are_walked() {
    let ctx = gpu();
    let mut scene = dfsph_tank(false, 4);
    scene.kernel_radius = 3.0 * scene.spacing;
    if let BoundaryMethod::Particles(b) = &mut scene.effects.boundary {
        b.pressure = wgsph::scene::SamplePressure::Solved;
    }
    let lattice = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    let particles = squeezed(&scene, stirred(&lattice, &ctx, 11), 0.8);
    let boundary = reference_for(&scene, &lattice, &particles).boundary;

    let h2 = (scene.kernel_radius as f64).powi(2);
    let within = |a: [f64; 3], b: [f64; 3]| {
        let r2: f64 = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum();
        r2 < h2 && r2 >= 1e-12 * h2
    };
    let fluid: Vec<[f64; 3]> = particles
        .iter()
        .map(|p| p.position.map(|x| x as f64))
        .collect();
    let walls: Vec<[f64; 3]> = boundary.iter().map(|(x, _)| [x.x, x.y, x.z]).collect();
    let capacity = wgsph::sim::layout::STEP_NEIGHBOUR_CAPACITY as usize;
    let kinds = |counts: Vec<usize>| {
        let over = counts.iter().filter(|&&n| n > capacity).count();
        let listed = counts.iter().filter(|&&n| n > 0 && n <= capacity).count();
        (over, listed)
    };
    let (walls_over, walls_listed) = kinds(
        walls
            .iter()
            .map(|&w| fluid.iter().filter(|&&f| within(w, f)).count())
            .collect(),
    );
    let (fluid_over, fluid_listed) = kinds(
        fluid
            .iter()
            .map(|&f| walls.iter().filter(|&&w| within(f, w)).count())
            .collect(),
    );
    println!(
        "walls with more than {capacity} fluid neighbours: {walls_over} (listed: {walls_listed}); \
         fluid particles with more than {capacity} wall neighbours: {fluid_over} (listed: {fluid_listed})"
    );
    assert!(
        walls_over > 0 && walls_listed > 0 && fluid_over > 0 && fluid_listed > 0,
        "the test needs both kinds on both lists"
    );

    let label = "three-spacing kernel";
    let (sim, mut reference) = divergence_solve_matches(&ctx, &scene, &particles, label);
    sim.run_recorded(&ctx, |e| {
        sim.record_forces(e);
        assert!(sim.record_pass(e, PassKind::DfsphPredict));
        assert!(sim.record_pass(e, PassKind::DensitySolve));
    });
    reference.forces();
    reference.dfsph_predict();
    reference.density_solve();
    let err = velocity_error(&sim.read_sorted(&ctx).unwrap(), &reference.sorted);
    println!("{label}: after the density solve, worst velocity error {err:.2e}");
    assert!(err < 1e-4, "{label}: density solve off by {err:e}");
    assert!(reference.dfsph_walls.iter().any(|w| w.kappa_density > 0.0));
}
