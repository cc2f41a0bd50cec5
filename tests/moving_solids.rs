//! `[solid.motion]`: solids that move on a prescribed path push the fluid as walls do. A box
//! mesh keyframed 5 cm into a tank of water: at every frame no fluid particle stands inside
//! the piston where the CPU's pose (`Motion::pose`) puts it (less half a spacing), the water
//! keeps up with its face (the nearest particle within 1.5 spacings of it), nothing is
//! non-finite, and the guard never acts; the same across a domain periodic along z. A paddle
//! turning in a cylinder stirs the water its way.

mod common;

use common::*;
use glam::DVec3;
use wgsph::run::FrameStepper;

#[test]
fn a_keyframed_piston_pushes_the_water_and_keeps_it_out() {
    piston_pushes_the_water_and_keeps_it_out(&load_scene("tests/scenes/mesh_piston.toml"));
}

/// The same piston across a domain periodic along z: its wall particles are found across the
/// seam as the static walls' are.
#[test]
fn a_piston_across_a_periodic_domain_pushes_the_water_and_keeps_it_out() {
    let path = scene_path("tests/scenes/mesh_piston.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let periodic = text.replace(
        "max = [0.4, 0.2, 0.1]\n",
        "max = [0.4, 0.2, 0.1]\nperiodic = [\"z\"]\n",
    );
    assert_ne!(periodic, text, "the scene's domain moved");
    let scene = wgsph::Scene::from_toml(&periodic, &path).unwrap();
    assert!(scene.periodic[2]);
    piston_pushes_the_water_and_keeps_it_out(&scene);
}

fn piston_pushes_the_water_and_keeps_it_out(scene: &wgsph::Scene) {
    let piston = &scene.solids[0];
    let motion = piston.motion.as_ref().expect("the piston moves");
    let s = scene.spacing as f64;
    let ctx = gpu();
    let mut stepper = FrameStepper::new(&ctx, scene).unwrap();
    let mut peak_speed = 0.0f32;
    while let Some((frame, _)) = stepper.advance(&ctx, scene).unwrap() {
        let t = frame as f64 / scene.frame_rate as f64;
        let particles = stepper.sim.read_particles(&ctx).unwrap();
        assert_finite_and_inside(scene, &particles);
        let face = motion
            .pose(t)
            .apply(DVec3::new(piston.bounds.max.x as f64, 0.0, 0.0))
            .x;
        let nearest = particles
            .iter()
            .map(|p| p.position[0] as f64)
            .fold(f64::INFINITY, f64::min);
        let speed = particles
            .iter()
            .map(|p| glam::Vec3::from(p.velocity).length())
            .fold(0.0, f32::max);
        peak_speed = peak_speed.max(speed);
        println!(
            "t = {t:.2}: face at {face:.4} m, nearest particle {nearest:.4} m ({:+.2} spacings), fastest {speed:.3} m/s",
            (nearest - face) / s
        );
        assert!(
            nearest > face - 0.5 * s,
            "t = {t:.2}: a particle at x = {nearest:.4} stands in the piston (face at {face:.4})"
        );
        assert!(
            nearest < face + 1.5 * s,
            "t = {t:.2}: the water at x = {nearest:.4} lags the face at {face:.4}"
        );
        assert_eq!(stepper.guard_events, 0, "t = {t:.2}: the guard had to act");
    }
    assert!(peak_speed > 0.05, "the piston hardly moved the water");
}

/// A paddle turning at 60 rpm about a cylinder's axis: no fluid particle stands inside the
/// paddle where the CPU's pose puts it (less half a spacing), the water takes up the paddle's
/// turn (its angular momentum about the axis has the paddle's sign, and its mean angular
/// velocity is a tenth of the paddle's or more by 0.5 s), and the guard never acts.
#[test]
fn a_turning_paddle_stirs_the_water_its_way() {
    let scene = load_scene("tests/scenes/stirrer.toml");
    let paddle = &scene.solids[1];
    let motion = paddle.motion.as_ref().expect("the paddle turns");
    let wgsph::scene::motion::Motion::Rotation { pivot, axis, rate } = *motion else {
        panic!("the paddle turns at a steady rate");
    };
    let s = scene.spacing as f64;
    let (lo, hi) = (paddle.bounds.min.as_dvec3(), paddle.bounds.max.as_dvec3());
    let ctx = gpu();
    let mut stepper = FrameStepper::new(&ctx, &scene).unwrap();
    let mut spin = 0.0;
    while let Some((frame, _)) = stepper.advance(&ctx, &scene).unwrap() {
        let t = frame as f64 / scene.frame_rate as f64;
        let particles = stepper.sim.read_particles(&ctx).unwrap();
        assert_finite_and_inside(&scene, &particles);
        let pose = motion.pose(t);
        let (mut momentum, mut inertia) = (0.0, 0.0);
        for p in &particles {
            let x = DVec3::from(p.position.map(f64::from));
            let rest = pose.pivot + pose.rotation.inverse() * (x - pose.pivot - pose.offset);
            let inside = rest.cmpgt(lo + 0.5 * s).all() && rest.cmplt(hi - 0.5 * s).all();
            assert!(
                !inside,
                "t = {t:.2}: a particle at {x:?} stands in the paddle"
            );
            let arm = (x - pivot) - axis * (x - pivot).dot(axis);
            let v = DVec3::from(p.velocity.map(f64::from));
            momentum += arm.cross(v).dot(axis);
            inertia += arm.length_squared();
        }
        spin = momentum / inertia;
        println!("t = {t:.2}: the water's mean angular velocity {spin:.3} rad/s (the paddle's {rate:.3})");
        assert_eq!(stepper.guard_events, 0, "t = {t:.2}: the guard had to act");
    }
    assert!(
        spin > 0.1 * rate,
        "the water turns at {spin:.3} rad/s, the paddle at {rate:.3}"
    );
}

/// The solids as meshes beside the particles: a moving piston as `vtk/solids_NNNNN.vtu` (in
/// `NAME_solids.pvd`) and `ply/solids_NNNNN.ply` each frame, where the CPU's pose puts it; a
/// still solid once, as `vtk/solids.vtu` and `ply/solids.ply`.
#[test]
fn solids_are_exported_where_they_stand() {
    let out = tempfile::tempdir().unwrap();
    let moving = out.path().join("moving");
    run_outputs("tests/scenes/mesh_piston.toml", 3, "vtk,ply", &moving);
    let scene = load_scene("tests/scenes/mesh_piston.toml");
    let piston = &scene.solids[0];
    let motion = piston.motion.as_ref().unwrap();
    let pvd = std::fs::read_to_string(moving.join("mesh_piston_solids.pvd")).unwrap();
    assert_eq!(pvd.matches("vtk/solids_").count(), 3, "{pvd}");
    for frame in 0..3u32 {
        let t = frame as f64 / scene.frame_rate as f64;
        let points = vtu_points(&moving.join(format!("vtk/solids_{frame:05}.vtu")));
        assert_eq!(points.len(), 3 * piston.triangles.vertices.len());
        for (p, rest) in points.chunks(3).zip(&piston.triangles.vertices) {
            let expected = motion.pose(t).apply(*rest);
            let got = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            assert!(
                (got - expected).length() < 1e-6,
                "frame {frame}: {got} against {expected}"
            );
        }
        assert!(moving.join(format!("ply/solids_{frame:05}.ply")).is_file());
    }
    let still = out.path().join("still");
    run_outputs("tests/scenes/mesh_piston_still.toml", 2, "vtk,ply", &still);
    assert_eq!(vtu_points(&still.join("vtk/solids.vtu")).len(), 3 * 8);
    assert!(still.join("ply/solids.ply").is_file());
    assert!(!still.join("vtk/solids_00000.vtu").exists());
}
