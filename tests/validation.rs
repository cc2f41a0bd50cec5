//! Validation against experiment: the dam break of Martin & Moyce (1952). The surge front of
//! scenes/martin_moyce.toml (boundary particles, Tait, adaptive step) must follow the
//! measurements with an RMS relative error under 10% over the measured points, and the run must
//! last until the front reaches the far wall.

mod common;

use common::*;
use wgsph::validation::{load_front_data, surge_front};

#[test]
fn dam_break_front_follows_martin_and_moyce() {
    let ctx = gpu();
    let scene = load_scene("scenes/martin_moyce.toml");
    let data = load_front_data(&scene_path("validation/martin_moyce_1952_front_n2_2.csv")).unwrap();
    assert_eq!(data.len(), 15);
    let result = surge_front(&ctx, &scene, &data).unwrap();
    println!("{}", result.markdown());
    assert_eq!(
        result.points.len(),
        data.len(),
        "the run ended before the last measurement"
    );
    assert!(
        result.rms_relative_error < 0.10,
        "RMS relative error {:.1}% (bound 10%)",
        100.0 * result.rms_relative_error
    );
    let tank = (scene.domain.size().x as f64) / result.a;
    let reached = result.samples.iter().map(|s| s.front).fold(0.0, f64::max);
    assert!(
        reached > 0.95 * tank,
        "the front stopped at Z = {reached}, the far wall is at {tank}"
    );
    // The column starts 2a high and falls.
    let first = result.samples.first().unwrap().column;
    let last = result.samples.last().unwrap().column;
    assert!(first > 1.9 && first < 2.1, "initial column {first}");
    assert!(
        last < 0.75 * first,
        "the column did not fall: {first} -> {last}"
    );
}
