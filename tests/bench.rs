//! `wgsph bench --sizes` on two tiny sizes writes its CSV (a row per size, finite numbers), its
//! table (with the per-pass breakdown and the bytes-per-particle floor) and its plot.

mod common;

use common::wgsph;

#[test]
fn bench_sizes_writes_csv_table_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let result = wgsph(&[
        "bench",
        "--sizes",
        "400,1200",
        "--steps",
        "5",
        "--warmup",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        result.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&result.stderr)
    );
    let csv = std::fs::read_to_string(out.join("sizes.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(header.contains(&"particle_steps_per_second") && header.contains(&"forces_ms"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2, "{csv}");
    for row in &rows {
        assert_eq!(row.len(), header.len());
        assert!(row.iter().all(|v| v.is_finite() && *v >= 0.0), "{row:?}");
    }
    // Sizes land near what was asked (the lattice rounds), in the same tank.
    let (small, large) = (rows[0][0], rows[1][0]);
    assert!((small / 400.0 - 1.0).abs() < 0.35, "{small}");
    assert!((large / 1200.0 - 1.0).abs() < 0.35, "{large}");
    let table = std::fs::read_to_string(out.join("sizes.md")).unwrap();
    for needle in [
        "Adapter: ",
        "Per pass at",
        "floor bytes per particle",
        "must move at least",
    ] {
        assert!(table.contains(needle), "{needle:?} missing:\n{table}");
    }
    let plot = image::open(out.join("sizes.png")).unwrap();
    assert_eq!((plot.width(), plot.height()), (960, 640));
}

/// Steps `frames` output frames of `scene` as `wgsph run` does and reads the state back.
fn stepped(ctx: &wgsph::GpuContext, scene: &wgsph::Scene, frames: u32) -> Vec<wgsph::Particle> {
    let mut stepper = wgsph::run::FrameStepper::new(ctx, scene).unwrap();
    for _ in 0..frames {
        stepper.advance(ctx, scene).unwrap().expect("a frame");
    }
    stepper.sim.read_particles(ctx).unwrap()
}

#[test]
fn a_profile_times_every_pass_of_a_dfsph_run_and_leaves_its_state_unchanged() {
    use wgsph::gpu::profile;
    let ctx = common::gpu();
    let scene = common::load_scene("scenes/martin_moyce_dfsph.toml");
    let frames = 3;
    let plain = stepped(&ctx, &scene, frames);
    profile::start(&ctx).unwrap();
    let profiled = stepped(&ctx, &scene, frames);
    let profile = profile::finish(&ctx).unwrap().expect("the profile");
    assert!(!profile::active());
    // Timestamps are written around the passes, never into them.
    assert_eq!(
        bytemuck::cast_slice::<_, u8>(&plain),
        bytemuck::cast_slice::<_, u8>(&profiled),
        "the profiled run's state differs"
    );
    let passes = |label: &str| {
        profile
            .get(label)
            .unwrap_or_else(|| panic!("no {label:?} in {:?}", profile.labels))
            .passes
    };
    for label in [
        "grid_count",
        "density",
        "dfsph_factor",
        "divergence_solve: correct",
        "divergence_solve: walls",
        "density_solve: source",
        "density_solve: check",
        "forces",
        "integrate",
    ] {
        assert!(passes(label) > 0, "{label}");
    }
    // Each step's solve begins, checks its first residual and every recorded iteration, and
    // ends; each iteration corrects, then predicts (the warm start adds one correct).
    let steps = passes("integrate");
    assert_eq!(
        passes("density_solve: check"),
        passes("density_solve: source") + 2 * steps,
        "{:?}",
        profile.labels
    );
    assert_eq!(
        passes("density_solve: correct"),
        passes("density_solve: source")
    );
    for (label, time) in &profile.labels {
        assert!(
            time.nanoseconds.is_finite() && time.nanoseconds >= 0.0,
            "{label}"
        );
    }
    let density = profile.get("density").unwrap().nanoseconds;
    assert!(density > 0.0 && profile.total_nanoseconds() > density);
}

#[test]
fn bench_profile_prints_a_table_of_every_pass() {
    let result = common::wgsph(&[
        "bench",
        "--profile",
        "--frames",
        "2",
        common::scene_path("tests/scenes/tiny.toml")
            .to_str()
            .unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(
        result.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&result.stderr)
    );
    for needle in [
        "### tiny (",
        "| pass | passes per step | ms per step | share of GPU time |",
        "| density | 1.00 |",
        "| forces | 1.00 |",
        "| **all** |",
    ] {
        assert!(stdout.contains(needle), "{needle:?} missing:\n{stdout}");
    }
}

#[test]
fn the_overlap_bench_steps_an_adaptive_scene_within_its_cfl_limit() {
    // An adaptive scene's `dt` is only its largest step: taken as the fixed step of the
    // one-step frames, 0.01 s breaks the CFL condition at the first frame.
    let ctx = common::gpu();
    let mut scene = common::load_scene("scenes/martin_moyce.toml");
    assert!(scene.adaptive.is_some());
    scene.dt = 0.01;
    let dir = tempfile::tempdir().unwrap();
    let run = wgsph::measure::output_bench::overlap_run(&ctx, &scene, 3, dir.path())
        .unwrap_or_else(|e| panic!("the overlap bench refused an adaptive scene: {e}"));
    assert_eq!((run.frames, run.particles), (3, 1200));
    assert!(run.steps_only_s > 0.0 && run.outputs_only_s > 0.0 && run.both_s > 0.0);
}
