//! Validation against experiment: the dam break of Martin & Moyce (1952). The surge front of
//! scenes/martin_moyce.toml (boundary particles, Tait, adaptive step) and of
//! scenes/martin_moyce_dfsph.toml (the same column with the DFSPH solver) must follow the
//! measurements with an RMS relative error under 10% over the measured points, under 6% with the
//! measurements' clock origin fitted (the simulation leading them by a positive offset), and the
//! run must last until the front reaches the far wall.

mod common;

use common::*;
use wgsph::measure::validation::{load_front_data, surge_front};
use wgsph::scene::PressureModel;

#[test]
fn dam_break_front_follows_martin_and_moyce() {
    let scene = load_scene("scenes/martin_moyce.toml");
    assert!(matches!(scene.effects.pressure, PressureModel::Tait(_)));
    front_follows_the_measurements(&scene);
}

#[test]
fn dfsph_dam_break_front_follows_martin_and_moyce() {
    let scene = load_scene("scenes/martin_moyce_dfsph.toml");
    let tait = load_scene("scenes/martin_moyce.toml");
    assert!(matches!(scene.effects.pressure, PressureModel::Dfsph(_)));
    // The same experiment: only the solver (and the walls' sampling it needs) differ.
    assert_eq!(scene.fluids[0].region, tait.fluids[0].region);
    assert_eq!(scene.domain, tait.domain);
    assert_eq!(scene.spacing, tait.spacing);
    front_follows_the_measurements(&scene);
}

fn front_follows_the_measurements(scene: &wgsph::Scene) {
    let ctx = gpu();
    let data = load_front_data(&scene_path("validation/martin_moyce_1952_front_n2_2.csv")).unwrap();
    assert_eq!(data.len(), 15);
    let result = surge_front(&ctx, scene, &data).unwrap();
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
    // The front's course, its start left out: the simulation leads the measurements by a
    // clock offset and then follows them.
    let fit = result.clock_fit;
    assert!(
        fit.rms_relative_error < 0.06,
        "with the clock origin fitted (offset T = {:.3}) the RMS relative error is {:.1}% (bound 6%)",
        fit.offset,
        100.0 * fit.rms_relative_error
    );
    assert!(
        fit.offset > 0.0 && fit.offset < wgsph::measure::validation::ClockFit::MAX_OFFSET,
        "the fitted offset T = {} is at an end of its range",
        fit.offset
    );
    // Weakly compressible: the densest 1% of the fluid away from the walls stays within 2% of
    // the rest density in every frame.
    let compression = result.largest_compression();
    assert!(
        compression.away_from_walls < 0.02,
        "the 99th percentile of rho / rho0 away from the walls reached 1 + {:.4} (bound 2%)",
        compression.away_from_walls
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
