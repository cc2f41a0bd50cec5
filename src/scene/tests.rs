//! The scene's own invariants: the bundled default parses, and a frame count given on the
//! command line is exact (and checks moving solids' paths over a longer run).

use super::*;

#[test]
fn default_scene_parses() {
    let scene = Scene::default_scene();
    assert_eq!(scene.name, "dam_break");
    assert!(scene.frame_count() > 1);
}

#[test]
fn frames_override_sets_duration() {
    let mut scene = Scene::default_scene();
    scene.set_frame_count(5).unwrap();
    assert_eq!(scene.frame_count(), 5);
    assert!(scene.set_frame_count(0).is_err());
}

#[test]
fn frames_override_is_exact_where_an_f32_duration_is_not() {
    let mut scene = Scene::default_scene();
    for frames in [16_777_217, 999_999_999, 1_000_000_000, u32::MAX] {
        scene.set_frame_count(frames).unwrap();
        assert_eq!(scene.frame_count(), frames);
        assert_eq!(scene.run_length().0, frames as f64);
    }
}

#[test]
fn adaptive_defaults_are_those_of_an_empty_table() {
    let parsed: AdaptiveTimeStep = toml::from_str("").unwrap();
    assert_eq!(parsed, AdaptiveTimeStep::default());
}

#[test]
fn frames_past_the_duration_check_the_moving_solids_paths_again() {
    let tiny = include_str!("../../tests/scenes/tiny.toml").replace(
        "method = \"impulse\"\nrestitution = 0.3",
        "method = \"dummy_particles\"",
    );
    // A piston pushed 1 m along x by t = 1 s: inside the domain over the scene's 0.1 s.
    let text = format!(
        "{tiny}\n[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.15, 0.0, 0.02]\n\n[solid.motion]\nkind = \"keyframes\"\ntimes = [0.0, 1.0]\noffsets = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]\n"
    );
    let mut scene = Scene::from_toml(&text, Path::new("scenes/bad.toml")).unwrap();
    scene.set_frame_count(3).unwrap();
    let message = scene.set_frame_count(31).unwrap_err().to_string();
    for needle in [
        "bad.toml",
        "solid[0].motion",
        "out of the domain",
        "--frames 31",
    ] {
        assert!(message.contains(needle), "no {needle:?}: {message}");
    }
}
