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
