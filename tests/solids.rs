//! `[[solid]]` meshes as walls. The hydrostatic tank built from a mesh (the unit box scaled to
//! the tank, unturned; a cylinder; the box turned by 30 degrees about the vertical), on a
//! domain without walls of its own: the all-particle pressure slope over 15-85% of the depth,
//! averaged over the last quarter second, within 2% of rho0 g (the turned box within 3%: its
//! walls cut the lattice at an angle and the slope falls 2-3% short), every frame's density in
//! that band within 1% of its median, not one guard event; the unturned box mesh's slope
//! within 1% of the box tank's. A closed mesh box
//! without viscosity keeps its energy within 5% over 0.5 s, as the box does. A `[[fluid]] mesh`
//! fills its mesh on the domain lattice.

mod common;

use common::*;
use glam::DVec3;
use wgsph::measure::validation::hydrostatic::{fill_height, DepthBand};
use wgsph::run::FrameStepper;
use wgsph::sim::boundary::boundary_samples;
use wgsph::sim::params::Grid;
use wgsph::Scene;

/// Runs a tank to its end: the depth band's slope averaged over the last quarter second and
/// the largest density spread then, asserting no guard event in any frame.
fn settle(scene: &Scene) -> (f64, f64) {
    let ctx = gpu();
    let mut stepper = FrameStepper::new(&ctx, scene).unwrap();
    let (mut slopes, mut spread) = (Vec::new(), 0.0f64);
    while let Some((frame, _)) = stepper.advance(&ctx, scene).unwrap() {
        let t = frame as f64 / scene.frame_rate as f64;
        let particles = stepper.sim.read_particles(&ctx).unwrap();
        assert_finite_and_inside(scene, &particles);
        let band = DepthBand::measure(scene, &particles, fill_height(scene));
        println!("{}: t = {t:.2}: {band}", scene.name);
        if t >= scene.duration as f64 - 0.25 - 1e-9 {
            slopes.push(band.slope_ratio);
            spread = spread.max(band.density_spread);
        }
        assert_eq!(stepper.guard_events, 0, "t = {t:.2}: the guard had to act");
    }
    let slope = slopes.iter().sum::<f64>() / slopes.len() as f64;
    println!(
        "{}: slope {slope:.4} x rho0 g, density spread {:.3}%",
        scene.name,
        100.0 * spread
    );
    (slope, spread)
}

#[test]
fn the_unturned_box_mesh_samples_the_box_tanks_walls() {
    let boxed = load_scene("scenes/hydrostatic_tank.toml");
    let meshed = load_scene("tests/scenes/mesh_tank_box.toml");
    let sites = |scene: &Scene| {
        let mut s: Vec<[i64; 3]> = boundary_samples(scene, Grid::for_scene(scene))
            .unwrap()
            .samples
            .iter()
            .map(|s| [s[0], s[1], s[2]].map(|c| (c as f64 / scene.spacing as f64).floor() as i64))
            .collect();
        s.sort();
        s
    };
    assert_eq!(sites(&boxed), sites(&meshed));
    assert_eq!(boxed.fluid_particle_count(), meshed.fluid_particle_count());
}

#[test]
fn mesh_tanks_hold_the_hydrostatic_state_as_the_box_tank_does() {
    let (box_slope, _) = settle(&load_scene("scenes/hydrostatic_tank.toml"));
    for path in [
        "tests/scenes/mesh_tank_box.toml",
        "scenes/hydrostatic_tank_mesh.toml",
        "tests/scenes/mesh_tank_cylinder.toml",
    ] {
        let (slope, spread) = settle(&load_scene(path));
        let bound = if path.contains("hydrostatic_tank_mesh") {
            0.03
        } else {
            0.02
        };
        assert!(
            (slope - 1.0).abs() < bound,
            "{path}: slope {slope:.4} x rho0 g"
        );
        assert!(
            spread < 0.01,
            "{path}: density spread {:.3}%",
            100.0 * spread
        );
        if path.contains("mesh_tank_box") {
            assert!(
                (slope / box_slope - 1.0).abs() < 0.01,
                "{path}: slope {slope:.4}, the box tank's {box_slope:.4}"
            );
        }
    }
}

#[test]
fn a_closed_mesh_box_keeps_its_energy_and_never_touches_the_guard() {
    let scene = load_scene("tests/scenes/mesh_closed_box.toml");
    assert!(scene.effects.viscosity.is_none() && !scene.domain_walls);
    let run = energy_run(&scene);
    println!(
        "mesh box: energy drift {:.3}% over {} s, {} guard events",
        100.0 * run.drift,
        scene.duration,
        run.guard_events
    );
    assert!(run.drift < 0.05, "energy drift {:.2}%", 100.0 * run.drift);
    assert_eq!(run.guard_events, 0);
    assert!(
        run.final_kinetic > 0.05 * run.initial,
        "the block hardly moves"
    );
}

#[test]
fn no_fluid_particle_starts_inside_a_solid() {
    let scene = load_scene("scenes/hydrostatic_tank_mesh.toml");
    let tank = &scene.solids[0];
    let particles = wgsph::sim::init::lattice_particles(&scene);
    assert!(!particles.is_empty());
    for p in &particles {
        let x = DVec3::from(p.position.map(f64::from));
        let d = tank.fluid_side_distance(x);
        assert!(
            d >= 0.49 * scene.spacing as f64,
            "a particle at {x:?} stands {d:.4} m from the tank's inside"
        );
    }
    // The turned tank holds about as much water as its volume to the fill height, less the
    // half spacing its wall particles take at each side.
    let s = scene.spacing as f64;
    let volume = (0.15 - s) * (0.1 - s) * 0.3;
    let filled = particles.len() as f64 * (scene.spacing as f64).powi(3);
    assert!(
        (filled / volume - 1.0).abs() < 0.1,
        "{filled:.5} m^3 of lattice for {volume:.5} m^3 of tank"
    );
}

/// A box block that does not start on the domain's lattice still meets a solid's wall
/// particles a whole spacing away: beside solids a box takes the domain lattice's sites.
#[test]
fn a_box_block_off_the_lattice_keeps_a_spacing_from_the_solids_walls() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes/mesh_piston_still.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let shifted = text.replace("min = [0.06, 0.0, 0.0]", "min = [0.0633, 0.0, 0.0]");
    assert_ne!(shifted, text, "the scene's fluid block moved");
    let scene = Scene::from_toml(&shifted, &path).unwrap();
    let s = scene.spacing as f64;
    let walls = wgsph::scene::solid::wall_sites(&scene);
    assert!(!walls.is_empty());
    let fluid: Vec<DVec3> = scene.fluid_sites().map(|(p, _)| p.as_dvec3()).collect();
    assert!(fluid.len() > 1000, "{} sites", fluid.len());
    for p in &fluid {
        let nearest = walls
            .iter()
            .map(|(w, _)| (*w - *p).length())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest > 0.99 * s,
            "a fluid site at {p:?} stands {nearest:.4} m from a wall particle"
        );
        assert!(p.x > 0.0633, "a fluid site at {p:?} lies outside its block");
    }
}

/// `[[fluid]] mesh`: the cylinder tank filled from the cylinder mesh itself holds exactly the
/// sites of the box block its container cuts (both on the domain's lattice); in the open, the
/// mesh holds its volume's worth of particles.
#[test]
fn a_fluid_mesh_fills_its_mesh_on_the_domain_lattice() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/scenes/mesh_tank_cylinder.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let cut_box = Scene::from_toml(&text, &path).unwrap();
    let from_mesh = text.replace(
        "[[fluid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.15, 0.3, 0.15]\n",
        "[[fluid]]\nmesh = \"../../assets/meshes/cylinder.obj\"\nscale = [0.07, 0.3, 0.07]\ntranslate = [0.075, 0.0, 0.075]\n",
    );
    assert_ne!(from_mesh, text, "the scene's fluid block moved");
    let filled = Scene::from_toml(&from_mesh, &path).unwrap();
    let sites = |scene: &Scene| -> Vec<[i64; 3]> {
        let mut out: Vec<[i64; 3]> = scene
            .fluid_sites()
            .map(|(p, _)| (p / scene.spacing * 2.0).round().as_i64vec3().to_array())
            .collect();
        out.sort();
        out
    };
    let (box_sites, mesh_sites) = (sites(&cut_box), sites(&filled));
    assert!(box_sites.len() > 1000, "{} sites", box_sites.len());
    assert_eq!(box_sites, mesh_sites);
    assert_eq!(filled.fluid_particle_count(), box_sites.len() as u64);
    // Without the container, the lattice inside the mesh holds its volume, to the lattice's
    // count of a circle of 5.6 spacings' radius in each layer.
    let container = "[[solid]]\nmesh = \"../../assets/meshes/cylinder.obj\"\nscale = [0.07, 0.35, 0.07]\ntranslate = [0.075, 0.0, 0.075]\ninverted = true\n";
    assert!(from_mesh.contains(container));
    let open = from_mesh
        .replace(container, "")
        .replace("walls = false\n", "");
    let open = Scene::from_toml(&open, &path).unwrap();
    assert!(open.solids.is_empty());
    let s = open.spacing as f64;
    let volume = std::f64::consts::PI * 0.07 * 0.07 * 0.3;
    let lattice = open.fluid_particle_count() as f64 * s * s * s;
    assert!(
        (lattice / volume - 1.0).abs() < 0.05,
        "{lattice:.6} m^3 of lattice for {volume:.6} m^3 of mesh"
    );
}

/// A domain without walls removes the particles that leave it, and counts them: each frame's
/// VTU holds the particles not yet removed, all inside the domain, run.json's count per frame
/// is the VTU's shortfall, and the guard never acts.
#[test]
fn particles_leaving_a_domain_without_walls_are_removed_and_counted() {
    let out = tempfile::tempdir().unwrap();
    let scene = load_scene("tests/scenes/outflow.toml");
    let frames = scene.frame_count();
    run_outputs("tests/scenes/outflow.toml", frames, "vtk", out.path());
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.path().join("run.json")).unwrap())
            .unwrap();
    let total = run["particles"].as_u64().unwrap();
    assert_eq!(run["guard_events"].as_u64(), Some(0), "the guard acted");
    let mut last_removed = 0;
    for entry in run["frame_log"].as_array().unwrap() {
        let frame = entry["frame"].as_u64().unwrap();
        let removed = entry["removed_particles"].as_u64().unwrap();
        assert!(
            removed >= last_removed,
            "frame {frame}: a removed particle came back"
        );
        last_removed = removed;
        let points = vtu_points(&out.path().join(format!("vtk/frame_{frame:05}.vtu")));
        assert_eq!(
            points.len() as u64 / 3,
            total - removed,
            "frame {frame}: the VTU is not the particles left"
        );
        let (lo, hi) = (scene.domain.min, scene.domain.max);
        for p in points.chunks(3) {
            let inside = (0..3).all(|a| p[a] >= lo[a] && p[a] <= hi[a]);
            assert!(inside, "frame {frame}: {p:?} is outside the domain");
        }
    }
    assert!(last_removed > 0, "no particle left the domain");
    assert_eq!(run["removed_particles"].as_u64(), Some(last_removed));
}
