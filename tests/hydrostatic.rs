//! The hydrostatic tank (scenes/hydrostatic_tank.toml: 0.3 m deep, Tait with c about ten times
//! sqrt(2 g H), conservative dummy walls and the Wendland kernel, a damped settling phase until
//! 0.4 s, then free until 1 s). Over the last quarter second, the bounds of docs/validation.md:
//! - the pressure-depth slope, averaged over the frames, within 3% of rho0 g;
//! - every frame's interior density within 1% of rho0;
//! - no gap at the walls: every particle next to a side wall or the floor (centre within one
//!   spacing, below the two surface kernel radii) within 4% of rho0;
//! - at rest: rms speed under 1% of sqrt(2 g H), and no energy gained in the free phase: the
//!   total energy (kinetic, potential, compression) of the last frame at most that of the end
//!   of settling (to 1e-5 of it, the f32 positions' resolution of the potential energy). The
//!   kinetic energy alone may rise from the damped phase's floor to the free tank's noise while
//!   potential and compression energy fall.
//!
//! With dummy walls, measured as a user would over every particle between 15% and 85% of the
//! depth (no wall band left out): the slope averaged over the frames within 2% of rho0 g
//! (with the scene's lattice-normalised gradient; with the kernel's own, whose lattice sum falls
//! 5% short at two spacings, the slope was 2-5% steep at every spacing),
//! every frame's density within 1% of its median, the 99th percentile speed under
//! 0.02 sqrt(g H), and not one guard event.
//!
//! The same tank with DFSPH and a compliant constraint of the same c
//! (scenes/hydrostatic_tank_dfsph_compliant.toml: lattice walls, which DFSPH needs, the kernel
//! gradient correction and a density tolerance of 0.001%) is held to the same bounds. Measured
//! on lavapipe: docs/validation.md, "DFSPH".

mod common;

use common::*;
use wgsph::measure::validation::energy::total_energy;
use wgsph::measure::validation::HydrostaticState;
use wgsph::scene::{BoundaryMethod, PressureModel};
use wgsph::{SimOptions, Simulation};

/// Runs a tank scene and asserts every bound of the module's comment.
fn settle_to_the_hydrostatic_state(path: &str) {
    let interior_bound = 0.01;
    let ctx = gpu();
    let scene = load_scene(path);
    let g = scene.effects.gravity_vector().length() as f64;
    let depth = scene.fluids[0].region.size().y as f64;
    let wave_speed = (2.0 * g * depth).sqrt();
    let c = match scene.effects.pressure {
        PressureModel::Tait(tait) => tait.speed_of_sound,
        PressureModel::Dfsph(d) => d.speed_of_sound.expect("a compliant DFSPH tank"),
        _ => panic!("the tank is meant to use Tait or compliant DFSPH"),
    } as f64;
    assert!(
        (8.0..=12.0).contains(&(c / wave_speed)),
        "c = {c} m/s is not about ten times {wave_speed:.2} m/s"
    );
    let settle_end = scene.effects.damping.map(|d| d.until as f64).unwrap_or(0.0);
    let duration = scene.duration as f64;
    assert!(duration - settle_end >= 0.5, "too short a free phase");

    let dummy_walls = matches!(scene.effects.boundary, BoundaryMethod::DummyParticles(_));
    let mut sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    let mut measured = Vec::new();
    let mut energy_after_settling = None;
    for frame in 1..scene.frame_count() {
        let t = frame as f64 / scene.frame_rate as f64;
        let stats = sim.advance_to(&ctx, t).unwrap();
        let particles = sim.read_particles(&ctx).unwrap();
        assert_finite_and_inside(&scene, &particles);
        let state = HydrostaticState::measure(&scene, &particles);
        let health = sim.health(&ctx, stats.dt_max).unwrap();
        if dummy_walls {
            assert_eq!(health.guard_events, 0, "t = {t:.2}: the guard had to act");
        }
        match stats.dfsph {
            Some(d) => println!(
                "t = {t:.2}: {state} | {} steps, {:.1} density iterations, {} not converged",
                d.steps, d.density_iterations_mean, d.not_converged
            ),
            None => println!("t = {t:.2}: {state}; {}", state.band),
        }
        if energy_after_settling.is_none() && t >= settle_end - 1e-9 {
            energy_after_settling = Some(total_energy(&scene, &particles));
        }
        if t >= duration - 0.25 - 1e-9 {
            measured.push(state);
        }
    }
    assert!(
        measured.len() >= 4,
        "too few frames in the last quarter second"
    );

    let slope = measured.iter().map(|s| s.slope_ratio).sum::<f64>() / measured.len() as f64;
    println!("mean slope over the last quarter second: {slope:.4} x rho0 g");
    for s in &measured {
        assert!(s.interior_count > 300, "interior too small: {s}");
        assert!(
            s.interior_density_deviation < interior_bound,
            "interior density off by more than {:.1}%: {s}",
            100.0 * interior_bound
        );
        let (lo, hi) = s.wall_layer_density;
        assert!(
            lo > 0.96 && hi < 1.04,
            "wall layer outside 4% of rho0 (a gap or a pile-up at the wall): {s}"
        );
        let rms_speed = (2.0 * s.kinetic_energy).sqrt();
        assert!(
            rms_speed < 0.01 * wave_speed,
            "not at rest: rms speed {rms_speed:.4} m/s (bound {:.4}): {s}",
            0.01 * wave_speed
        );
    }
    let settled = energy_after_settling.expect("frames after the settling phase");
    let last = total_energy(&scene, &sim.read_particles(&ctx).unwrap());
    println!("total energy after settling {settled:.6e} J/kg, at the end {last:.6e} J/kg");
    assert!(
        last <= settled * (1.0 + 1e-5),
        "the tank gained energy after settling: {settled:.6e} -> {last:.6e} J/kg"
    );
    assert!(
        (slope - 1.0).abs() < 0.03,
        "pressure slope {slope:.4} x rho0 g (bound: within 3%)"
    );
    if dummy_walls {
        let band_slope =
            measured.iter().map(|s| s.band.slope_ratio).sum::<f64>() / measured.len() as f64;
        println!("15-85% depth band, mean slope over the last quarter second: {band_slope:.4}");
        assert!(
            (band_slope - 1.0).abs() < 0.02,
            "depth-band slope {band_slope:.4} x rho0 g (bound: within 2%)"
        );
        for s in &measured {
            assert!(s.band.count > 1000, "band too small: {}", s.band);
            assert!(s.band.density_spread < 0.01, "{}", s.band);
            assert!(s.band.speed_p99_ratio < 0.02, "{}", s.band);
        }
    }
}

#[test]
fn tank_settles_to_the_hydrostatic_state() {
    settle_to_the_hydrostatic_state("scenes/hydrostatic_tank.toml");
}

#[test]
fn compliant_dfsph_tank_settles_to_the_hydrostatic_state_as_the_tait_tank_does() {
    settle_to_the_hydrostatic_state("scenes/hydrostatic_tank_dfsph_compliant.toml");
}
