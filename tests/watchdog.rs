//! The run-time watchdog: every frame is checked on the GPU for non-finite values, particles far
//! outside the domain and a broken CFL condition. A fixed-step run stops with an error naming the
//! frame, the first bad particle and the likely cause, and writes the last good state as VTK; an
//! adaptive run first retries the frame with a smaller step.

mod common;

use common::*;
use wgsph::run::{run_scene, RunOptions, MAX_FRAME_RETRIES};
use wgsph::scene::{AdaptiveTimeStep, MullerViscosity, Outputs, Viscosity};
use wgsph::sim::watchdog::Problem;
use wgsph::{Error, Particle, Scene, SimOptions, Simulation};

fn options(dir: &std::path::Path) -> RunOptions {
    RunOptions {
        out_dir: dir.to_path_buf(),
        outputs: Outputs {
            png: true,
            gif: false,
            vtk: true,
            ply: false,
            surface: false,
            restart_interval: 1,
        },
        show_progress: false,
        takeover: wgsph::run::Takeover::Overwrite,
        resume_command: String::new(),
        image_size_source: "[camera] width and height",
    }
}

/// Explicit viscosity far past its stable step (h^2 / nu is 80 times smaller than dt): the
/// velocities grow without bound within the first frame, though the scene starts at rest.
fn exploding_scene() -> Scene {
    let mut scene = load_scene("tests/scenes/tiny.toml");
    scene.effects.viscosity = Some(Viscosity::Muller(MullerViscosity { mu: 20_000.0 }));
    scene.set_frame_count(4).unwrap();
    scene
}

#[test]
fn the_gpu_report_finds_non_finite_and_escaped_particles() {
    let ctx = gpu();
    let scene = load_scene("tests/scenes/tiny.toml");
    let mut particles: Vec<Particle> = wgsph::sim::init::lattice_particles(&scene);
    let healthy = Simulation::with_particles(&ctx, &scene, &particles, SimOptions::default())
        .unwrap()
        .health(&ctx, scene.dt)
        .unwrap();
    assert_eq!(healthy.problem(), None, "{healthy:?}");
    assert!(healthy.courant > 0.0 && healthy.courant < 1.0);

    particles[17].velocity[1] = f32::NAN;
    particles[40].position[0] = scene.domain.max.x + 3.0 * scene.kernel_radius;
    particles[90].density = f32::INFINITY;
    let sim = Simulation::with_particles(&ctx, &scene, &particles, SimOptions::default()).unwrap();
    let health = sim.health(&ctx, scene.dt).unwrap();
    assert_eq!(health.non_finite, 2, "{health:?}");
    assert_eq!(health.outside, 1, "{health:?}");
    assert_eq!(health.first_bad, Some(17));
    assert_eq!(health.problem(), Some(Problem::NonFinite { count: 2 }));
    let (what, _) = health.diagnose(&sim.params, &sim.plan.specialisation, &particles);
    assert!(what.contains("particle 17"), "{what}");
}

#[test]
fn a_blow_up_stops_the_run_with_frame_particle_cause_and_the_last_good_state() {
    let ctx = gpu();
    let scene = exploding_scene();
    let dir = tempfile::tempdir().unwrap();
    let error = run_scene(&ctx, &scene, &options(dir.path())).unwrap_err();
    let message = error.to_string();
    println!("{message}");
    let Error::Unstable {
        frame, last_good, ..
    } = &error
    else {
        panic!("expected an instability error, got {error}");
    };
    assert_eq!(*frame, 1, "{message}");
    for needle in [
        "frame 1",
        "particle",
        "Likely cause: the explicit viscosity",
        "time.dt",
        "last_good_frame_00000.vtu",
    ] {
        assert!(
            message.contains(needle),
            "{needle:?} missing from: {message}"
        );
    }
    // The last good state is the frame before, finite and complete; nothing of the bad frame
    // was written.
    let path = last_good.as_ref().expect("the last good state");
    let points = vtu_points(path);
    assert_eq!(
        points.len(),
        3 * wgsph::sim::init::lattice_particles(&scene).len()
    );
    assert!(points.iter().all(|v| v.is_finite()));
    assert!(dir.path().join("frames/frame_00000.png").exists());
    assert!(!dir.path().join("frames/frame_00001.png").exists());
    assert!(!dir.path().join("vtk/frame_00001.vtu").exists());
}

#[test]
fn a_fixed_step_that_breaks_the_cfl_condition_is_stopped_at_once() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    // 40 m/s with dt = 1 ms and h = 4 cm: Courant number (7.75 + 40) 0.001 / 0.04 = 1.2.
    scene.fluids[0].velocity = glam::Vec3::new(40.0, 0.0, 0.0);
    let dir = tempfile::tempdir().unwrap();
    let message = run_scene(&ctx, &scene, &options(dir.path()))
        .unwrap_err()
        .to_string();
    println!("{message}");
    for needle in ["frame 0", "CFL", "Courant number", "time.dt"] {
        assert!(
            message.contains(needle),
            "{needle:?} missing from: {message}"
        );
    }
}

#[test]
fn an_adaptive_run_retries_a_failed_frame_with_a_smaller_step() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    // A CFL factor of 2.5 breaks the condition; halving it twice (0.625) holds. The largest
    // step (20 ms, halved with it) does not cap it first.
    scene.dt = 0.02;
    scene.adaptive = Some(AdaptiveTimeStep {
        cfl: 2.5,
        force_factor: 0.25,
        viscous_factor: 0.125,
        min_dt: 1e-6,
    });
    scene.set_frame_count(4).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let summary = run_scene(&ctx, &scene, &options(dir.path())).unwrap();
    println!("{summary}");
    assert_eq!(summary.retried_frames, 2, "{summary}");
    assert!(summary.to_string().contains("2 retried"));
    assert_eq!(summary.files_with_extension("vtu"), 4);

    // A blow-up that the retries' smaller steps (down to 1/8 ms, the floor halving with them)
    // cannot stop ends in the error.
    let mut scene = exploding_scene();
    scene.adaptive = Some(AdaptiveTimeStep {
        cfl: 0.4,
        force_factor: 0.25,
        viscous_factor: 0.125,
        min_dt: scene.dt,
    });
    let dir = tempfile::tempdir().unwrap();
    let error = run_scene(&ctx, &scene, &options(dir.path())).unwrap_err();
    println!("{error}");
    assert!(matches!(error, Error::Unstable { frame: 1, .. }), "{error}");
    // Frame by frame: the failed frame was retried the allowed number of times, each retry
    // halving the CFL factor.
    let mut stepper = wgsph::run::FrameStepper::new(&ctx, &scene).unwrap();
    let error = loop {
        match stepper.advance(&ctx, &scene) {
            Ok(Some(_)) => continue,
            Ok(None) => panic!("the exploding scene ran to its end"),
            Err(error) => break error,
        }
    };
    assert!(matches!(error, Error::Unstable { frame: 1, .. }), "{error}");
    assert_eq!(stepper.retries, MAX_FRAME_RETRIES);
    let halved = 0.4 / 2f32.powi(MAX_FRAME_RETRIES as i32);
    assert!(
        (stepper.sim.params.cfl - halved).abs() < 1e-6,
        "cfl {}",
        stepper.sim.params.cfl
    );
}

#[test]
fn the_cli_exits_non_zero_on_an_unstable_run() {
    let text = std::fs::read_to_string(scene_path("tests/scenes/tiny.toml"))
        .unwrap()
        .replace("mu = 0.5", "mu = 20000.0");
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("exploding.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.path().join("out");
    let result = wgsph(&[
        "run",
        scene.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("unstable at frame 1"), "{stderr}");
    assert!(out.join("last_good_frame_00000.vtu").exists());
    assert!(!stderr.contains("panicked"), "{stderr}");
}
