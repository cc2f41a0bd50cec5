//! Surface tension (Akinci 2013): a cube of fluid in zero gravity relaxes towards a sphere. The
//! measured sphericity, sqrt(5/3) R_g / (mean distance of the outermost tenth from the centre),
//! is 0.93 for the initial lattice cube and rises; it must rise by at least 0.1 and then settle
//! (change by less than 0.03 over the last quarter second).

mod common;

use common::*;
use glam::Vec3;
use wgsph::{Particle, SimOptions, Simulation};

fn sphericity(particles: &[Particle]) -> f32 {
    let centre = particles
        .iter()
        .map(|p| Vec3::from(p.position))
        .sum::<Vec3>()
        / particles.len() as f32;
    let mut d: Vec<f32> = particles
        .iter()
        .map(|p| (Vec3::from(p.position) - centre).length())
        .collect();
    let gyration = (d.iter().map(|r| r * r).sum::<f32>() / d.len() as f32).sqrt();
    d.sort_by(f32::total_cmp);
    let tenth = (d.len() / 10).max(1);
    let outer = d[d.len() - tenth..].iter().sum::<f32>() / tenth as f32;
    (5.0f32 / 3.0).sqrt() * gyration / outer
}

#[test]
fn a_cube_in_zero_gravity_relaxes_towards_a_sphere() {
    let ctx = gpu();
    let scene = load_scene("scenes/surface_tension_cube.toml");
    assert!(scene.effects.gravity.is_none() && scene.effects.surface_tension.is_some());
    let mut sim = Simulation::new(&ctx, &scene, SimOptions::default()).unwrap();
    sim.prime(&ctx);
    let mut history = vec![sphericity(&sim.read_particles(&ctx).unwrap())];
    for frame in 1..scene.frame_count() {
        sim.advance_to(&ctx, frame as f64 / scene.frame_rate as f64)
            .unwrap();
        let particles = sim.read_particles(&ctx).unwrap();
        assert_finite_and_inside(&scene, &particles);
        history.push(sphericity(&particles));
    }
    println!("sphericity per frame: {history:.3?}");
    let (first, last) = (history[0], *history.last().unwrap());
    assert!(first < 0.95, "the initial cube measures {first}");
    assert!(
        last > first + 0.1,
        "sphericity rose only from {first} to {last}"
    );
    let quarter = history.len() / 4;
    let tail = &history[history.len() - quarter..];
    let spread = tail.iter().cloned().fold(f32::MIN, f32::max)
        - tail.iter().cloned().fold(f32::MAX, f32::min);
    assert!(
        spread < 0.03,
        "sphericity still changing by {spread} at the end: {tail:?}"
    );
    // Without surface tension the same cube stays a cube (nothing pulls it round).
    let mut plain = scene.clone();
    plain.effects.surface_tension = None;
    let mut sim = Simulation::new(&ctx, &plain, SimOptions::default()).unwrap();
    sim.advance_to(&ctx, 0.5).unwrap();
    let without = sphericity(&sim.read_particles(&ctx).unwrap());
    assert!(
        without < first + 0.05,
        "without surface tension sphericity went to {without}"
    );
}
