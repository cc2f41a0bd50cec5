//! Density against the analytic lattice sum, a short dam break that stays finite and inside the
//! box, and the decided behaviour for coincident particles and particles outside the grid.

mod common;

use common::*;
use glam::Vec3;
use wgsph::sim::calibration::lattice_kernel_sum;
use wgsph::sim::init::lattice_particles;
use wgsph::sim::smoothing::poly6_coef;
use wgsph::{NeighbourSearch, Particle, Simulation};

#[test]
fn interior_lattice_density_equals_the_analytic_poly6_sum() {
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    // A block far from every wall, so the pseudo wall particle adds nothing.
    scene.domain.min = Vec3::splat(-1.0);
    scene.domain.max = Vec3::splat(1.0);
    scene.fluids[0].region.min = Vec3::splat(-0.1);
    scene.fluids[0].region.max = Vec3::splat(0.1);
    let particles = lattice_particles(&scene);
    let sim = Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    sim.run_recorded(&ctx, |e| {
        sim.record_sort(e);
        sim.record_density(e);
    });
    let sorted = sim.read_sorted(&ctx).unwrap();

    let (s, h) = (scene.spacing as f64, scene.kernel_radius as f64);
    let analytic = sim.params.mass as f64 * lattice_kernel_sum(scene.kernel, s, h);
    // The analytic sum is the lattice the mass was calibrated on: it is the rest density.
    assert!((analytic - scene.material.rest_density as f64).abs() < 1e-3);
    let centre = Vec3::ZERO;
    let mut interior = 0;
    for p in &sorted {
        let depth = 0.1 - (Vec3::from(p.position) - centre).abs().max_element();
        if depth as f64 > h {
            let rel = (p.density as f64 - analytic).abs() / analytic;
            assert!(
                rel < 1e-4,
                "particle {}: density {} vs analytic {analytic}, rel {rel:e}",
                p.id,
                p.density
            );
            interior += 1;
        }
    }
    assert!(interior > 0, "no interior particles were checked");
    // Every particle, surface ones included, against a naive all-pairs f64 sum.
    let coef = poly6_coef(h);
    let mut lightest = f64::INFINITY;
    for p in &sorted {
        let xi = Vec3::from(p.position).as_dvec3();
        let sum: f64 = particles
            .iter()
            .map(|q| (xi - Vec3::from(q.position).as_dvec3()).length_squared())
            .filter(|&r2| r2 < h * h)
            .map(|r2| coef * (h * h - r2).powi(3))
            .sum();
        let expected = sim.params.mass as f64 * sum;
        let rel = (p.density as f64 - expected).abs() / expected;
        assert!(
            rel < 1e-4,
            "particle {}: density {} vs all-pairs {expected}",
            p.id,
            p.density
        );
        lightest = lightest.min(expected);
    }
    // Surface particles miss neighbours: the check covered non-uniform densities too.
    assert!(lightest < 0.9 * analytic, "lightest particle {lightest}");
    // Cross-check the kernel normalisation itself: W_poly6 integrates to one.
    let steps = 200;
    let dr = h / steps as f64;
    let integral: f64 = (0..steps)
        .map(|k| {
            let r = (k as f64 + 0.5) * dr;
            4.0 * std::f64::consts::PI * r * r * coef * (h * h - r * r).powi(3) * dr
        })
        .sum();
    assert!((integral - 1.0).abs() < 1e-3, "poly6 integral {integral}");
}

#[test]
fn short_dam_break_stays_finite_and_inside_the_box() {
    let ctx = gpu();
    let scene = load_scene("scenes/dam_break.toml");
    let mut sim = Simulation::new(&ctx, &scene, NeighbourSearch::Grid).unwrap();
    let n = sim.particle_count() as usize;
    let start = sim.read_particles(&ctx).unwrap();
    let initial_height = start.iter().map(|p| p.position[1]).fold(0.0f32, f32::max);
    sim.step(&ctx, 300);
    let particles = sim.read_particles(&ctx).unwrap();
    assert_finite_and_inside(&scene, &particles);
    assert_ids_complete(&particles, n);
    // The column collapses: it moved and spread along the floor, and nothing shot far up.
    let front = particles
        .iter()
        .map(|p| p.position[0])
        .fold(0.0f32, f32::max);
    assert!(
        front > 0.3,
        "the front should have run along the floor, at x = {front}"
    );
    let top = particles
        .iter()
        .map(|p| p.position[1])
        .fold(0.0f32, f32::max);
    assert!(top < initial_height * 1.5, "particles rose to {top}");
    let mean_density = particles.iter().map(|p| p.density).sum::<f32>() / n as f32;
    let rho0 = scene.material.rest_density;
    assert!(
        (0.6 * rho0..1.4 * rho0).contains(&mean_density),
        "mean density {mean_density}"
    );
}

/// Decided behaviour: coincident particles never produce NaN and are never lost. Where their
/// pressure is positive (inside fluid, or stacked densely) they push apart along a fixed
/// pseudo-random direction per pair; an isolated pair at zero pressure feels no force and may
/// stay together, finite.
#[test]
fn coincident_particles_separate_without_nan() {
    let ctx = gpu();
    let scene = load_scene("tests/scenes/tiny.toml");
    let mut particles = lattice_particles(&scene);
    // A duplicate of a particle inside the block, ...
    let inside = particles[particles.len() / 2];
    let twin = particles.len();
    particles.push(Particle::new(twin as u32, inside.position, [0.0; 3]));
    // ... ten particles stacked on one point in mid-air, and an isolated pair on the floor.
    let stack: Vec<usize> = (0..10).map(|k| particles.len() + k).collect();
    for &i in &stack {
        particles.push(Particle::new(i as u32, [0.2, 0.15, 0.05], [0.0; 3]));
    }
    let pair = [particles.len(), particles.len() + 1];
    for &i in &pair {
        particles.push(Particle::new(i as u32, [0.25, 0.01, 0.05], [0.0; 3]));
    }
    let mut sim =
        Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    sim.step(&ctx, 20);
    let mut after = sim.read_particles(&ctx).unwrap();
    assert_finite_and_inside(&scene, &after);
    assert_ids_complete(&after, particles.len());
    after.sort_by_key(|p| p.id);
    let gap = |a: usize, b: usize| {
        (Vec3::from(after[a].position) - Vec3::from(after[b].position)).length()
    };
    assert!(
        gap(inside.id as usize, twin) > 1e-4,
        "the duplicate inside the fluid did not separate"
    );
    let closest_in_stack = stack
        .iter()
        .flat_map(|&a| stack.iter().filter(move |&&b| b > a).map(move |&b| (a, b)))
        .map(|(a, b)| gap(a, b))
        .fold(f32::INFINITY, f32::min);
    assert!(
        closest_in_stack > 1e-4,
        "the stack did not separate (closest pair {closest_in_stack} m)"
    );
    assert!(after[pair[0]].density > 0.0 && after[pair[1]].density > 0.0);
}

#[test]
fn particles_outside_the_grid_are_kept_and_put_back_in_the_box() {
    let ctx = gpu();
    let scene = load_scene("tests/scenes/tiny.toml");
    let particles = vec![
        Particle::new(0, [-0.5, 0.1, 0.05], [0.0; 3]),
        Particle::new(1, [0.15, 5.0, 0.05], [0.0; 3]),
        Particle::new(2, [0.15, 0.1, -3.0], [1.0, 0.0, -1.0]),
        Particle::new(3, [0.15, 0.1, 0.05], [0.0; 3]),
    ];
    let mut sim =
        Simulation::with_particles(&ctx, &scene, &particles, NeighbourSearch::Grid).unwrap();
    sim.step(&ctx, 2);
    let after = sim.read_particles(&ctx).unwrap();
    assert_ids_complete(&after, particles.len());
    assert_finite_and_inside(&scene, &after);
}

#[test]
fn pressure_follows_the_selected_equation_of_state() {
    use wgsph::scene::{EquationOfStateParams, PressureModel};
    let ctx = gpu();
    for ideal_gas in [false, true] {
        for clamp in [true, false] {
            let mut scene = load_scene("tests/scenes/tiny.toml");
            let params = EquationOfStateParams {
                stiffness: scene
                    .effects
                    .pressure
                    .stiffness(scene.material.rest_density),
                clamp_negative: clamp,
                force: None,
            };
            scene.effects.pressure = if ideal_gas {
                PressureModel::IdealGas(params)
            } else {
                PressureModel::Yan(params)
            };
            let eos = scene.effects.pressure;
            let sim = Simulation::new(&ctx, &scene, NeighbourSearch::Grid).unwrap();
            sim.run_recorded(&ctx, |e| {
                sim.record_sort(e);
                sim.record_density(e);
            });
            let sorted = sim.read_sorted(&ctx).unwrap();
            let (k, rho0) = (params.stiffness as f64, scene.material.rest_density as f64);
            let (mut below, mut above) = (0, 0);
            for p in &sorted {
                let rho = p.density as f64;
                let mut expected = match eos {
                    PressureModel::Yan(_) => k * ((rho / rho0).powi(3) - 1.0),
                    PressureModel::IdealGas(_) => k * (rho - rho0),
                    PressureModel::Tait(_) | PressureModel::Dfsph(_) => {
                        unreachable!("not among the models tested here")
                    }
                };
                if clamp {
                    expected = expected.max(0.0);
                }
                let tolerance = 1e-4 * k.max(expected.abs()) * (rho / rho0).max(1.0);
                assert!(
                    (p.pressure as f64 - expected).abs() < tolerance,
                    "{eos:?} clamp={clamp}: density {rho} gave pressure {} instead of {expected}",
                    p.pressure
                );
                if rho < rho0 * 0.999 {
                    below += 1
                } else if rho > rho0 * 1.001 {
                    above += 1
                }
            }
            // The block has light surface particles and (wall-corner) dense ones: both branches ran.
            assert!(below > 0 && above > 0, "below {below}, above {above}");
        }
    }
}
