//! The adaptive time step: dt follows the CFL condition, every output frame is landed on exactly,
//! a very stiff equation of state stays stable, and each frame's steps are in the run log.

mod common;

use common::*;
use wgsph::scene::{AdaptiveTimeStep, PressureModel, TaitParams};
use wgsph::{SimOptions, Simulation};

fn adaptive(cfl: f32) -> AdaptiveTimeStep {
    AdaptiveTimeStep {
        cfl,
        force_factor: 0.25,
        viscous_factor: 0.125,
        min_dt: 1e-6,
    }
}

#[test]
fn adaptive_steps_follow_the_cfl_condition_and_land_on_every_frame() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    scene.dt = 0.004;
    scene.adaptive = Some(adaptive(0.4));
    let c = scene
        .effects
        .pressure
        .speed_of_sound(scene.material.rest_density);
    let cfl_bound = 0.4 * scene.kernel_radius / c;
    let mut sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    let mut total = 0;
    for frame in 1..=3u32 {
        let t = frame as f64 / scene.frame_rate as f64;
        let stats = sim.advance_to(&ctx, t).unwrap();
        assert!(
            (sim.simulated_time() - t).abs() < 1e-6,
            "frame {frame} at {}",
            sim.simulated_time()
        );
        assert!(
            stats.dt_max <= cfl_bound * 1.0001,
            "dt {} above the CFL bound {cfl_bound}",
            stats.dt_max
        );
        // And from below: the largest step reaches the bound its speeds allow (v_max < c
        // here, so at least half of h / c), not a floor.
        assert!(
            stats.dt_max >= 0.5 * cfl_bound,
            "dt {} far below the CFL bound {cfl_bound}",
            stats.dt_max
        );
        assert!(stats.dt_min > 0.0 && stats.steps >= (t / 3.0 / cfl_bound as f64) as u64);
        total += stats.steps;
        let particles = sim.read_particles(&ctx).unwrap();
        assert_finite_and_inside(&scene, &particles);
    }
    assert_eq!(sim.steps_done(), total);
}

#[test]
fn a_very_stiff_equation_of_state_is_stable_with_the_adaptive_step() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    // c = 80 m/s: a fixed step of 1 ms would break the CFL condition twentyfold.
    scene.effects.pressure = PressureModel::Tait(TaitParams {
        speed_of_sound: 80.0,
        clamp_negative: true,
        force: None,
    });
    scene.dt = 0.001;
    scene.adaptive = Some(adaptive(0.4));
    let mut sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    let stats = sim.advance_to(&ctx, 0.05).unwrap();
    let bound = 0.4 * scene.kernel_radius / 80.0;
    assert!(
        stats.dt_max <= bound * 1.0001 && stats.dt_max > 0.5 * bound,
        "dt {}",
        stats.dt_max
    );
    let particles = sim.read_particles(&ctx).unwrap();
    assert_finite_and_inside(&scene, &particles);
    let rho0 = scene.material.rest_density;
    for p in &particles {
        assert!(
            p.density < 1.1 * rho0,
            "particle {} compressed to {}",
            p.id,
            p.density
        );
    }
    // A blow-up drives speeds towards c. The lattice's small density errors at the walls give
    // local speeds of about c * (drho / rho0), a few m/s; a tenth of c bounds them.
    let fastest = particles.iter().map(|p| p.speed()).fold(0.0f32, f32::max);
    println!("fastest particle {fastest} m/s");
    assert!(fastest < 8.0, "fastest particle {fastest} m/s");
}

#[test]
fn the_run_log_reports_each_frames_steps() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scene_path("tests/scenes/tiny.toml"))
        .unwrap()
        .replace(
            "frame_rate = 30.0",
            "frame_rate = 30.0\n\n[time.adaptive]\ncfl = 0.3",
        );
    let scene = dir.path().join("adaptive.toml");
    std::fs::write(&scene, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_wgsph"))
        .args([
            "run",
            "--quiet",
            "--frames",
            "3",
            "--outputs",
            "none",
            "--out",
        ])
        .arg(dir.path().join("out"))
        .arg(&scene)
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    for frame in 1..3 {
        assert!(log.contains(&format!("frame {frame}: t = ")), "{log}");
    }
    assert!(
        log.contains("time_step") && log.contains("steps, dt"),
        "{log}"
    );
}
