//! `wgsph bench`: step throughput, per-pass costs and the size sweep.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::Args;

use crate::gpu::GpuContext;
use crate::measure::bench::{
    bench_scene, effect_variants, markdown_table, pass_cost_table, pass_costs,
};
use crate::scene::Scene;
use crate::sim::{CellOrder, NeighbourSearch, SimOptions, Simulation};

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Scene files to measure [default: the bundled dam break].
    pub scenes: Vec<PathBuf>,
    /// Timed steps per measurement.
    #[arg(long, default_value_t = 100)]
    pub steps: u32,
    /// Untimed warm-up steps before each measurement.
    #[arg(long, default_value_t = 5)]
    pub warmup: u32,
    /// Also measure the all-pairs neighbour search (the paper's ablation).
    #[arg(long)]
    pub all_pairs: bool,
    /// Steps for the all-pairs measurement [default: --steps].
    #[arg(long)]
    pub all_pairs_steps: Option<u32>,
    /// Also measure the grid search without the per-cell id order (the cost of determinism).
    #[arg(long)]
    pub arbitrary_order: bool,
    /// Also measure a grid of half-kernel-radius cells (125 searched, ~42% less volume).
    #[arg(long)]
    pub half_cells: bool,
    /// Also measure density's other walk over the cells: the per-particle walk on a CPU
    /// adapter, the shared walk on a GPU (the same results, another time).
    #[arg(long)]
    pub other_walk: bool,
    /// Instead of throughput, time each pass of the plan for the scene and for variants of its
    /// effects (viscosity methods, no viscosity, no gravity): the cost of each effect.
    #[arg(long)]
    pub per_pass: bool,
    /// Instead, step each scene frame by frame as `wgsph run` does (no outputs) and time every
    /// compute pass with GPU timestamps: where a real run's time goes, DFSPH's iterations
    /// included.
    #[arg(long)]
    pub profile: bool,
    /// With --profile: only the first N output frames (frame 0 is the initial state).
    #[arg(long, value_name = "N", requires = "profile")]
    pub frames: Option<u32>,
    /// Instead, the dam break (or the one scene given) scaled to each particle count in the same
    /// tank, e.g. 10000,40000: whole-step and per-pass throughput, bytes per particle, a plot.
    #[arg(long, value_delimiter = ',', value_name = "N,N,...")]
    pub sizes: Option<Vec<u64>>,
    /// Instead, time one rendered frame of each scene's initial state in each style (particles,
    /// surface), read-back included.
    #[arg(long)]
    pub render: bool,
    /// Instead, time the surface mesh ([output] surface) of each scene's initial state, or with
    /// --sizes of the dam break scaled to each count (CPU only).
    #[arg(long)]
    pub surface: bool,
    /// Instead, the per-frame cost of each output (read-back, render, PNG, GIF, VTK, PLY) of
    /// each scene's initial state.
    #[arg(long)]
    pub outputs: bool,
    /// With --outputs: also run each scene for N frames of one step each with every output,
    /// with none, and the outputs alone (do the outputs overlap the steps?).
    #[arg(long, value_name = "N")]
    pub overlap: Option<u32>,
    /// Where --sizes writes its CSV, table and plot.
    #[arg(long, default_value = "out/bench")]
    pub out: PathBuf,
}

pub fn execute(args: BenchArgs) -> anyhow::Result<()> {
    let scenes = if args.scenes.is_empty() {
        vec![Scene::default_scene()]
    } else {
        args.scenes
            .iter()
            .map(|p| Scene::load(p))
            .collect::<Result<Vec<_>, _>>()?
    };
    if args.surface {
        return bench_surface(&args, &scenes);
    }
    let ctx = GpuContext::new()?;
    if args.render {
        return bench_render(&ctx, &scenes);
    }
    if args.outputs {
        return bench_outputs(&ctx, &args, &scenes);
    }
    if args.profile {
        return bench_profile(&ctx, &args, &scenes);
    }
    if let Some(sizes) = &args.sizes {
        return bench_sizes_command(&ctx, &args, &scenes, sizes);
    }
    if args.per_pass {
        for scene in &scenes {
            let mut columns = Vec::new();
            let mut variants = vec![("as written".to_string(), scene.clone())];
            variants.extend(effect_variants(scene));
            for (label, variant) in variants {
                eprintln!("bench: {} per pass, {label}", scene.name);
                let mut sim = Simulation::new(&ctx, &variant, SimOptions::default())?;
                sim.step(&ctx, args.warmup);
                ctx.wait_idle();
                // One untimed round first: the first run of each pipeline pays for its setup.
                pass_costs(&ctx, &sim, 1)?;
                columns.push((label, pass_costs(&ctx, &sim, args.steps)?));
            }
            println!(
                "### {} ({} particles)\n",
                scene.name,
                scene.fluid_particle_count()
            );
            print!("{}", pass_cost_table(&ctx.adapter_summary(), &columns));
            println!();
        }
        return Ok(());
    }
    let mut results = Vec::new();
    for scene in &scenes {
        let shared_by_default = crate::sim::DensityWalk::default()
            .shared_lanes(&ctx.adapter_info)
            .is_some();
        for (label, options) in crate::measure::bench::search_variants(
            args.half_cells,
            args.arbitrary_order,
            args.other_walk,
            shared_by_default,
        ) {
            eprintln!("bench: {} ({label})", scene.name);
            results.push(bench_scene(&ctx, scene, options, args.warmup, args.steps)?);
        }
        if args.all_pairs {
            eprintln!("bench: {} (all-pairs)", scene.name);
            let steps = args.all_pairs_steps.unwrap_or(args.steps);
            results.push(bench_scene(
                &ctx,
                scene,
                SimOptions {
                    search: NeighbourSearch::AllPairs,
                    cell_order: CellOrder::Arbitrary,
                    ..Default::default()
                },
                args.warmup.min(1),
                steps,
            )?);
        }
    }
    print!("{}", markdown_table(&ctx.adapter_summary(), &results));
    Ok(())
}

/// The shortest of three runs of `work` in seconds, with the last run's result.
fn best_of_three<T>(
    mut work: impl FnMut() -> crate::error::Result<T>,
) -> crate::error::Result<(f64, T)> {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..3 {
        let start = std::time::Instant::now();
        last = Some(work()?);
        best = best.min(start.elapsed().as_secs_f64());
    }
    Ok((best, last.expect("three runs")))
}

/// Renders in the timing of `bench --render`: at least this many of each style...
const RENDER_ROUNDS_MIN: usize = 7;
/// ...and more, up to this many, while a style has had under `RENDER_SECONDS` of renders.
const RENDER_ROUNDS_MAX: usize = 41;
const RENDER_SECONDS: f64 = 3.0;

/// One frame of each scene's initial state in each style (read-back included) after one
/// untimed render of each: the two styles take turns, round after round, so a change in the
/// machine's load falls on both, and each style's median render is reported.
fn bench_render(ctx: &GpuContext, scenes: &[Scene]) -> anyhow::Result<()> {
    use crate::scene::RenderStyle;
    println!(
        "rendered frames on {}, median of {RENDER_ROUNDS_MIN} to {RENDER_ROUNDS_MAX} alternating renders of each style\n",
        ctx.adapter_summary()
    );
    println!("| scene | particles | image | renders of each | particles style (ms) | surface style (ms) | surface / particles |");
    println!("|---|---:|---|---:|---:|---:|---:|");
    for scene in scenes {
        let sim = Simulation::new(ctx, scene, SimOptions::default())?;
        let renderers = [RenderStyle::Particles, RenderStyle::Surface].map(|style| {
            let mut styled = scene.clone();
            styled.render.style = style;
            crate::render::Renderer::new(ctx, &styled)
        });
        let render = |renderer: &crate::render::Renderer| -> crate::error::Result<f64> {
            let start = std::time::Instant::now();
            renderer.render(ctx, sim.particle_buffer(), sim.particle_count())?;
            Ok(start.elapsed().as_secs_f64())
        };
        let mut times = [Vec::new(), Vec::new()];
        for renderer in &renderers {
            render(renderer)?;
        }
        while times[0].len() < RENDER_ROUNDS_MAX
            && (times[0].len() < RENDER_ROUNDS_MIN
                || times.iter().any(|t| t.iter().sum::<f64>() < RENDER_SECONDS))
        {
            for (renderer, times) in renderers.iter().zip(&mut times) {
                times.push(render(renderer)?);
            }
        }
        eprintln!(
            "bench: {} rendered {} times in each style",
            scene.name,
            times[0].len()
        );
        let rounds = times[0].len();
        let [particles, surface] = times.map(|t| 1e3 * median(t));
        println!(
            "| {} | {} | {} x {} | {} | {:.1} | {:.1} | {:.2} |",
            scene.name,
            sim.particle_count(),
            scene.camera.width,
            scene.camera.height,
            rounds,
            particles,
            surface,
            surface / particles
        );
    }
    Ok(())
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

/// Each output's cost per frame, and with --overlap whether a run's outputs overlap its steps.
fn bench_outputs(ctx: &GpuContext, args: &BenchArgs, scenes: &[Scene]) -> anyhow::Result<()> {
    let dir = tempfile_dir(&args.out)?;
    println!(
        "per-frame cost of each output on {}, best of 3 (ms)\n",
        ctx.adapter_summary()
    );
    println!("| scene | particles | image | particle read-back | render + read-back | PNG | GIF frame | VTK | PLY |");
    println!("|---|---:|---|---:|---:|---:|---:|---:|---:|");
    for scene in scenes {
        eprintln!("bench: outputs of {}", scene.name);
        let c = crate::measure::output_bench::output_costs(ctx, scene, &dir)?;
        println!(
            "| {} | {} | {} x {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} |",
            c.scene,
            c.particles,
            c.image.0,
            c.image.1,
            c.readback_ms,
            c.render_ms,
            c.png_ms,
            c.gif_ms,
            c.vtk_ms,
            c.ply_ms
        );
    }
    if let Some(frames) = args.overlap {
        println!("\n{frames} frames of one step each (s); memory: the process's largest resident set in the first and last quarter of the run with every output (MiB)\n");
        println!("| scene | particles | steps alone | outputs alone | every output | every output / larger part | memory, first / last quarter |");
        println!("|---|---:|---:|---:|---:|---:|---:|");
        for scene in scenes {
            eprintln!(
                "bench: {} for {frames} frames, with and without outputs",
                scene.name
            );
            let r = crate::measure::output_bench::overlap_run(ctx, scene, frames, &dir)?;
            println!(
                "| {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.0} / {:.0} |",
                r.scene,
                r.particles,
                r.steps_only_s,
                r.outputs_only_s,
                r.both_s,
                r.overlap_ratio(),
                r.rss_first_quarter_kib as f64 / 1024.0,
                r.rss_last_quarter_kib as f64 / 1024.0
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    Ok(())
}

/// A fresh folder under `base` for files a benchmark writes and removes.
fn tempfile_dir(base: &std::path::Path) -> anyhow::Result<std::path::PathBuf> {
    let dir = base.join(format!("outputs_{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    Ok(dir)
}

/// The surface mesh of each scene's initial lattice (or of the one scene scaled to each of
/// --sizes): the best of three meshings, with the mesh's size.
fn bench_surface(args: &BenchArgs, scenes: &[Scene]) -> anyhow::Result<()> {
    let scenes: Vec<Scene> = match (&args.sizes, scenes) {
        (Some(sizes), [base]) => sizes
            .iter()
            .map(|&n| crate::measure::bench::scaled_scene(base, n))
            .collect(),
        (Some(_), _) => bail!("--surface --sizes scales one scene; give one (or none)"),
        (None, _) => scenes.to_vec(),
    };
    println!(
        "surface meshes of the initial state on the CPU ({} threads), best of 3\n",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    println!("| scene | particles | vertices | triangles | ms per mesh |");
    println!("|---|---:|---:|---:|---:|");
    for scene in &scenes {
        let particles = crate::sim::init::lattice_particles(scene);
        let (best, mesh) = best_of_three(|| {
            crate::export::surface::reconstruct(
                &particles,
                scene.spacing,
                scene.material.rest_density,
                &scene.surface,
            )
        })?;
        eprintln!(
            "bench: surface of {} ({} particles)",
            scene.name,
            particles.len()
        );
        println!(
            "| {} | {} | {} | {} | {:.1} |",
            scene.name,
            particles.len(),
            mesh.vertices.len(),
            mesh.triangles.len(),
            1e3 * best
        );
    }
    Ok(())
}

fn bench_sizes_command(
    ctx: &GpuContext,
    args: &BenchArgs,
    scenes: &[Scene],
    sizes: &[u64],
) -> anyhow::Result<()> {
    let [base] = scenes else {
        bail!("--sizes scales one scene; give one (or none for the bundled dam break)");
    };
    if sizes.is_empty() || sizes.contains(&0) {
        bail!("invalid option --sizes: give positive particle counts, e.g. 10000,40000");
    }
    // Every size must fit before any is run.
    for &size in sizes {
        let scene = crate::measure::bench::scaled_scene(base, size);
        crate::sim::data::check_limits(
            ctx,
            &scene.source,
            scene.fluid_particle_count(),
            crate::sim::params::Grid::for_scene(&scene),
        )?;
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("output folder {}", args.out.display()))?;
    let adapter = ctx.adapter_summary();
    let results =
        crate::measure::bench::bench_sizes(ctx, base, sizes, args.warmup, args.steps, |r| {
            eprintln!(
                "bench: {} particles, {:.3} ms per step, {:.3e} particle-steps/s",
                r.particles,
                r.ms_per_step(),
                r.particle_steps_per_second()
            );
        })?;
    let largest = results.last().map(|r| r.particles as u64).unwrap_or(1);
    // Large enough to leave the caches; a copy of less measures cache bandwidth.
    let bandwidth = crate::measure::bench::copy_bandwidth(ctx, (largest * 48).max(64 << 20));
    let table = crate::measure::bench::sizes_markdown(&adapter, &results, bandwidth);
    let files = [
        crate::export::write_text(
            &args.out.join("sizes.csv"),
            &crate::measure::bench::sizes_csv(&results),
        )?,
        crate::export::write_text(&args.out.join("sizes.md"), &table)?,
        crate::measure::bench::write_sizes_plot(&args.out.join("sizes.png"), &adapter, &results)?,
    ];
    print!("{table}");
    for f in files {
        println!("wrote {}", f.display());
    }
    Ok(())
}

/// `--profile`: each scene stepped frame by frame under the watchdog, as `wgsph run` steps it,
/// every compute pass timed; a table per scene of where the GPU's time went.
fn bench_profile(ctx: &GpuContext, args: &BenchArgs, scenes: &[Scene]) -> anyhow::Result<()> {
    for scene in scenes {
        let mut scene = scene.clone();
        if let Some(frames) = args.frames {
            scene.set_frame_count(frames)?;
        }
        let profiled = profile_run(ctx, &scene);
        // The profile ends with the run, whether or not the run got to its end.
        let profile = crate::gpu::profile::finish(ctx)?;
        let run = profiled?;
        let profile = profile.context("the profile ended before its run")?;
        print!(
            "{}",
            crate::measure::bench::profile_table(&ctx.adapter_summary(), &scene, &run, &profile)
        );
        println!();
    }
    Ok(())
}

fn profile_run(
    ctx: &GpuContext,
    scene: &Scene,
) -> anyhow::Result<crate::measure::bench::ProfiledRun> {
    use crate::run::FrameStepper;
    let mut stepper = FrameStepper::new(ctx, scene)?;
    ctx.wait_idle();
    crate::gpu::profile::start(ctx)?;
    let frames = scene.frame_count();
    let started = std::time::Instant::now();
    let mut run = crate::measure::bench::ProfiledRun {
        particles: stepper.sim.particle_count() as u64,
        ..Default::default()
    };
    while let Some((frame, stats)) = stepper.advance(ctx, scene)? {
        run.add_frame(&stats);
        crate::gpu::profile::flush(ctx)?;
        eprintln!(
            "bench: {} profile, frame {frame}/{}, {} steps",
            scene.name,
            frames - 1,
            run.steps
        );
    }
    run.wall_seconds = started.elapsed().as_secs_f64();
    run.simulated_seconds = stepper.sim.simulated_time();
    run.retries = stepper.retries;
    run.redone_frames = stepper.sim.dfsph_redone_frames();
    Ok(run)
}
