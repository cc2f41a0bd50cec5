//! The scene's own invariants: the bundled default parses, and a frame count given on the
//! command line is exact.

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
