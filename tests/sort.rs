//! The counting sort: every particle lands in its cell, offsets and counts agree, and the output
//! is a permutation of the input. Random configurations, seed printed.

mod common;

use common::*;
use wgsph::{CellOrder, NeighbourSearch, Particle, SimOptions, Simulation};

fn check_sort(sim: &Simulation, ctx: &wgsph::GpuContext, input: &[Particle], seed: u64) {
    sim.run_recorded(ctx, |e| sim.record_sort(e));
    let counts = sim.read_cell_counts(ctx).unwrap();
    let starts = sim.read_cell_starts(ctx).unwrap();
    let cells = sim.read_particle_cells(ctx).unwrap();
    let sorted = sim.read_sorted(ctx).unwrap();
    let n = input.len();

    // Counts match a CPU count, and starts are their exclusive prefix sum.
    let mut expected_counts = vec![0u32; counts.len()];
    for (i, p) in input.iter().enumerate() {
        let cell = sim.cell_of(p.position);
        assert_eq!(
            cells[i], cell,
            "seed {seed}: particle {i} binned into the wrong cell"
        );
        expected_counts[cell as usize] += 1;
    }
    assert_eq!(counts, expected_counts, "seed {seed}: cell counts");
    let mut running = 0u32;
    for (c, (&start, &count)) in starts.iter().zip(&counts).enumerate() {
        assert_eq!(start, running, "seed {seed}: start of cell {c}");
        running += count;
    }
    assert_eq!(
        running as usize, n,
        "seed {seed}: counts add up to the particle count"
    );

    // Each sorted slot lies in the range of the particle's own cell, and the output is a
    // permutation of the input.
    for (c, (&start, &count)) in starts.iter().zip(&counts).enumerate() {
        for slot in start..start + count {
            let p = &sorted[slot as usize];
            assert_eq!(
                sim.cell_of(p.position),
                c as u32,
                "seed {seed}: slot {slot}"
            );
        }
    }
    assert_ids_complete(&sorted, n);
    if sim.cell_order() == CellOrder::ById {
        for (c, (&start, &count)) in starts.iter().zip(&counts).enumerate() {
            let ids: Vec<u32> = (start..start + count)
                .map(|k| sorted[k as usize].id)
                .collect();
            assert!(
                ids.windows(2).all(|w| w[0] < w[1]),
                "seed {seed}: cell {c} not ordered by id: {ids:?}"
            );
        }
    }
    for p in &sorted {
        assert_eq!(
            p, &input[p.id as usize],
            "seed {seed}: particle {} changed",
            p.id
        );
    }
}

#[test]
fn sort_bins_random_particles_including_ones_outside_the_grid() {
    let ctx = gpu();
    let scene = load_scene("tests/scenes/tiny.toml");
    let seed = Rng::seed_from_env();
    println!("seed {seed}");
    let mut rng = Rng::new(seed);
    // Some particles lie outside the domain: they must be clamped into edge cells, not lost.
    let input = random_particles(&mut rng, 3000, [-0.05, -0.05, -0.05], [0.35, 0.25, 0.15]);
    for cell_order in [CellOrder::ById, CellOrder::Arbitrary] {
        let options = SimOptions {
            search: NeighbourSearch::Grid,
            cell_order,
            ..Default::default()
        };
        let sim = Simulation::with_particles(&ctx, &scene, &input, options).unwrap();
        check_sort(&sim, &ctx, &input, seed);
    }
}

#[test]
fn sort_with_a_three_level_scan() {
    // 200 x 80 x 80 = 1,280,000 cells: the scan needs three levels (1,280,000 -> 1,250 -> 2).
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    scene.domain.max = glam::Vec3::new(2.0, 0.8, 0.8);
    scene.spacing = 0.005;
    scene.kernel_radius = 0.01;
    let seed = Rng::seed_from_env();
    println!("seed {seed}");
    let mut rng = Rng::new(seed);
    let input = random_particles(&mut rng, 20_000, [0.0; 3], [2.0, 0.8, 0.8]);
    let sim = Simulation::with_particles(&ctx, &scene, &input, NeighbourSearch::Grid).unwrap();
    assert_eq!(sim.params.cell_count, 1_280_000);
    assert_eq!(wgsph::sim::layout::scan_level_lengths(1_280_000).len(), 3);
    check_sort(&sim, &ctx, &input, seed);
}

#[test]
fn half_radius_cells_sort_and_find_the_same_neighbours_and_densities() {
    // The grid of h/2 cells searched two cells out (docs/benchmarks.md) must bin exactly, find
    // the same neighbours within h, and give the same densities as the paper's kernel-radius
    // cells, up to float32 summation order; boundary particles included.
    let ctx = gpu();
    let seed = Rng::seed_from_env();
    println!("seed {seed} (rerun with WGSPH_SEED={seed})");
    let mut rng = Rng::new(seed);
    let scene = load_scene("scenes/hydrostatic_tank.toml");
    let lo = (scene.domain.min + 0.5 * scene.spacing).to_array();
    let hi = (scene.domain.max - 0.5 * scene.spacing).to_array();
    let input = random_particles(&mut rng, 2500, lo, hi);
    let half = SimOptions {
        cell_size: wgsph::CellSize::HalfKernelRadius,
        ..Default::default()
    };
    let sim = Simulation::with_particles(&ctx, &scene, &input, half).unwrap();
    assert_eq!(sim.plan.grid.cells_per_kernel_radius, 2, "{}", sim.plan);
    assert_eq!(sim.grid.cell_count(), 8 * 6 * 14 * 4);
    check_sort(&sim, &ctx, &input, seed);
    let paper = SimOptions {
        cell_size: wgsph::CellSize::KernelRadius,
        ..Default::default()
    };
    let full = Simulation::with_particles(&ctx, &scene, &input, paper).unwrap();
    let density_by_id = |sim: &Simulation| {
        sim.run_recorded(&ctx, |e| {
            sim.record_sort(e);
            sim.record_density(e);
        });
        let mut d: Vec<(u32, f32)> = sim
            .read_sorted(&ctx)
            .unwrap()
            .iter()
            .map(|p| (p.id, p.density))
            .collect();
        d.sort_by_key(|&(id, _)| id);
        d
    };
    let (a, b) = (density_by_id(&full), density_by_id(&sim));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| {
            assert_eq!(x.0, y.0);
            ((x.1 - y.1) / x.1).abs()
        })
        .fold(0.0, f32::max);
    println!("densities: worst relative difference {worst:.2e}");
    assert!(worst < 1e-5, "seed {seed}: densities differ by {worst:e}");
    let neighbours = |sim: &Simulation| {
        let sorted = sim.read_sorted(&ctx).unwrap();
        let (lists, _) = sim.neighbour_lists(&ctx, 256).unwrap();
        let mut by_id: Vec<(u32, Vec<u32>)> = sorted
            .iter()
            .zip(lists)
            .map(|(p, mut l)| {
                l.sort_unstable();
                (p.id, l)
            })
            .collect();
        by_id.sort_by_key(|(id, _)| *id);
        by_id
    };
    assert_eq!(
        neighbours(&full),
        neighbours(&sim),
        "seed {seed}: neighbour sets"
    );
}

#[test]
fn sort_with_a_one_workgroup_scan() {
    // About 60 x 40 x 3 cells: more than one scan block, few enough for the single
    // workgroup's scan (one dispatch, each lane a run of cells).
    let ctx = gpu();
    let mut scene = load_scene("tests/scenes/tiny.toml");
    scene.domain.max = glam::Vec3::new(0.6, 0.4, 0.03);
    scene.spacing = 0.005;
    scene.kernel_radius = 0.01;
    let seed = Rng::seed_from_env();
    println!("seed {seed}");
    let mut rng = Rng::new(seed);
    let input = random_particles(&mut rng, 5_000, [0.0; 3], [0.6, 0.4, 0.03]);
    let sim = Simulation::with_particles(&ctx, &scene, &input, NeighbourSearch::Grid).unwrap();
    let cells = sim.params.cell_count;
    assert!(cells > wgsph::sim::layout::SCAN_BLOCK, "{cells} cells");
    assert_eq!(wgsph::sim::layout::scan_level_lengths(cells).len(), 1);
    assert!(
        wgsph::sim::layout::single_workgroup_scan(cells),
        "the scan runs in one workgroup: {}",
        sim.plan
    );
    check_sort(&sim, &ctx, &input, seed);
}

#[test]
fn integrate_leaves_the_next_steps_cell_counts() {
    // Only a submission's first step runs grid_count; every later one sorts by the counts the
    // integrate before it made. After steps fast enough to cross cells, the counts must be
    // those of the state as it now is.
    let ctx = gpu();
    let scene = load_scene("tests/scenes/tiny.toml");
    let seed = Rng::seed_from_env();
    println!("seed {seed}");
    let mut rng = Rng::new(seed);
    let mut input = random_particles(&mut rng, 400, [0.01; 3], [0.29, 0.19, 0.09]);
    for p in &mut input {
        p.velocity = [0, 1, 2].map(|_| rng.range(-8.0, 8.0));
    }
    let mut sim = Simulation::with_particles(&ctx, &scene, &input, NeighbourSearch::Grid).unwrap();
    let cells_before: Vec<u32> = input.iter().map(|p| sim.cell_of(p.position)).collect();
    sim.step(&ctx, 3);
    ctx.wait_idle();
    let state = sim.read_particles(&ctx).unwrap();
    let counts = sim.read_cell_counts(&ctx).unwrap();
    let binned = sim.read_particle_cells(&ctx).unwrap();
    let mut expected = vec![0u32; counts.len()];
    let mut moved = 0;
    for (i, p) in state.iter().enumerate() {
        let cell = sim.cell_of(p.position);
        assert_eq!(
            binned[i], cell,
            "seed {seed}: particle {i} counted in the wrong cell"
        );
        expected[cell as usize] += 1;
        moved += (cell != cells_before[p.id as usize]) as usize;
    }
    assert!(
        moved > 100,
        "seed {seed}: only {moved} particles changed cell"
    );
    assert_eq!(counts, expected, "seed {seed}: cell counts after the steps");
}
