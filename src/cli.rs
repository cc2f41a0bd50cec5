//! The command line: a thin shell over the library.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::{Args, Parser, Subcommand};

use crate::bench::{bench_scene, effect_variants, markdown_table, pass_cost_table, pass_costs};
use crate::golden::{check_scene, Tolerance};
use crate::gpu::GpuContext;
use crate::run::{run_scene, RunOptions};
use crate::scene::{Outputs, Scene};
use crate::sim::init::lattice_particle_count;
use crate::sim::{CellOrder, CellSize, NeighbourSearch, SimOptions, Simulation};

#[derive(Debug, Parser)]
#[command(
    name = "wgsph",
    version,
    about = "Headless SPH fluid simulation and rendering on the GPU"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a scene and write PNG frames, a GIF, VTK (.vtu + .pvd) and PLY files.
    Run(RunArgs),
    /// Render a scene's frames and compare them with golden images (exit 1 on a mismatch).
    Check(CheckArgs),
    /// Validate against Martin & Moyce (1952): surge front and residual column of a dam break.
    Validate(ValidateArgs),
    /// Print the GPU adapter, backend and limits.
    Info,
    /// Sweep settings against error measures: what accuracy costs in wall time (CSV, table, plots).
    Study(StudyArgs),
    /// Summarise a written .vtu state: density, speed, energy and (with --scene) wall contact.
    Inspect(InspectArgs),
    /// Measure simulation throughput (particle-steps/s), grid search against all-pairs.
    Bench(BenchArgs),
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scene file (TOML); without one the bundled default dam break runs.
    pub scene: Option<PathBuf>,
    /// Output folder [default: out/<scene name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write exactly N output frames (frame 0 is the initial state); sets the duration.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Image size, e.g. 800x600.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Outputs to write, overriding the scene's [output] table: any of png,gif,vtk,ply or none.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub outputs: Option<Vec<String>>,
    /// Do not write PNG frames.
    #[arg(long)]
    pub no_png: bool,
    /// Do not write the GIF.
    #[arg(long)]
    pub no_gif: bool,
    /// Do not write VTK files.
    #[arg(long)]
    pub no_vtk: bool,
    /// Do not write PLY files.
    #[arg(long)]
    pub no_ply: bool,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the step's plan (its passes, the effects each applies, its buffers) and exit
    /// without simulating.
    #[arg(long)]
    pub plan: bool,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Folder of golden images frame_00000.png, frame_00001.png, ...
    #[arg(long, value_name = "DIR")]
    pub golden: PathBuf,
    /// Check exactly N frames (frame 0 is the initial state); sets the duration.
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Image size, e.g. 160x90.
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// (Re)write the golden images from this run instead of comparing.
    #[arg(long)]
    pub bless: bool,
    /// A pixel differs when a channel is off by more than this (0-255).
    #[arg(long, default_value_t = Tolerance::default().pixel_threshold)]
    pub pixel_threshold: u8,
    /// A frame fails when more than this percentage of its pixels differ.
    #[arg(long, default_value_t = 100.0 * Tolerance::default().max_differing_fraction)]
    pub max_differing_percent: f64,
    /// Hide the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The dam-break scene; its first fluid block is the column [default: the bundled
    /// scenes/martin_moyce.toml].
    pub scene: Option<PathBuf>,
    /// Measured front positions, T,Z [default: the bundled Martin & Moyce (1952) fronts,
    /// validation/martin_moyce_1952_front_n2_2.csv].
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Where the CSV, table and plot go.
    #[arg(long, default_value = "out/validation")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study definition (TOML) [default: the bundled scenes/studies/default.toml, with the
    /// scenes and data it names].
    pub study: Option<PathBuf>,
    /// Run each case's `quick` sweep and duration: a few minutes on a software GPU.
    #[arg(long)]
    pub quick: bool,
    /// Where the CSV, table and plots go.
    #[arg(long, default_value = "out/study")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct InspectArgs {
    /// A .vtu file written by `wgsph run`.
    pub file: PathBuf,
    /// The scene it came from: adds density over rho0 and the fraction of particles at walls.
    #[arg(long)]
    pub scene: Option<PathBuf>,
}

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
    /// Instead of throughput, time each pass of the plan for the scene and for variants of its
    /// effects (viscosity methods, no viscosity, no gravity): the cost of each effect.
    #[arg(long)]
    pub per_pass: bool,
    /// Instead, the dam break (or the one scene given) scaled to each particle count in the same
    /// tank, e.g. 10000,40000: whole-step and per-pass throughput, bytes per particle, a plot.
    #[arg(long, value_delimiter = ',', value_name = "N,N,...")]
    pub sizes: Option<Vec<u64>>,
    /// Where --sizes writes its CSV, table and plot.
    #[arg(long, default_value = "out/bench")]
    pub out: PathBuf,
}

pub fn main() -> ExitCode {
    // Mesa's Vulkan loader prints an alarming "error:" line when this is unset; any writable
    // folder silences it. Set before any thread exists.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let cli = Cli::parse();
    match execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

pub fn execute(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => run(args),
        Command::Check(args) => check(args),
        Command::Validate(args) => validate(args),
        Command::Info => info(),
        Command::Inspect(args) => inspect(args),
        Command::Study(args) => study(args),
        Command::Bench(args) => bench(args),
    }
}

fn load_scene(path: Option<&PathBuf>) -> anyhow::Result<Scene> {
    Ok(match path {
        Some(path) => Scene::load(path)?,
        None => Scene::default_scene(),
    })
}

/// Parses `WxH`.
pub fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let parse = || -> Option<(u32, u32)> {
        let (w, h) = text.split_once(['x', 'X'])?;
        Some((w.trim().parse().ok()?, h.trim().parse().ok()?))
    };
    parse().with_context(|| format!("--size must look like 800x600, got {text:?}"))
}

/// The outputs after `--outputs` and the `--no-*` flags.
pub fn choose_outputs(scene: Outputs, args: &RunArgs) -> anyhow::Result<Outputs> {
    let mut outputs = scene;
    if let Some(list) = &args.outputs {
        outputs = Outputs {
            png: false,
            gif: false,
            vtk: false,
            ply: false,
        };
        for item in list {
            match item.trim() {
                "png" => outputs.png = true,
                "gif" => outputs.gif = true,
                "vtk" => outputs.vtk = true,
                "ply" => outputs.ply = true,
                "none" => {}
                other => {
                    bail!("--outputs: unknown output {other:?}; valid: png, gif, vtk, ply, none")
                }
            }
        }
    }
    outputs.png &= !args.no_png;
    outputs.gif &= !args.no_gif;
    outputs.vtk &= !args.no_vtk;
    outputs.ply &= !args.no_ply;
    Ok(outputs)
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    let mut scene = load_scene(args.scene.as_ref())?;
    apply_frames_and_size(&mut scene, args.frames, args.size.as_ref())?;
    let mut options = RunOptions::for_scene(&scene);
    options.outputs = choose_outputs(scene.outputs, &args)?;
    options.show_progress = !args.quiet;
    if let Some(out) = args.out {
        options.out_dir = out;
    }
    let plan = Simulation::plan(
        &scene,
        lattice_particle_count(&scene),
        SimOptions::default(),
    );
    if args.plan {
        println!("{plan}");
        return Ok(());
    }
    let ctx = GpuContext::new()?;
    eprintln!("{plan}");
    eprintln!(
        "wgsph: {} on {}: {} frames, {} steps of {} s",
        scene.source.display(),
        ctx.adapter_summary(),
        scene.frame_count(),
        scene.steps_until_frame(scene.frame_count() - 1),
        scene.dt
    );
    let summary = run_scene(&ctx, &scene, &options)?;
    println!("{summary}");
    Ok(())
}

/// Applies `--frames` and `--size` to a scene.
fn apply_frames_and_size(
    scene: &mut Scene,
    frames: Option<u32>,
    size: Option<&String>,
) -> anyhow::Result<()> {
    if let Some(frames) = frames {
        scene.set_frame_count(frames)?;
    }
    if let Some(size) = size {
        let (w, h) = parse_size(size)?;
        scene.set_image_size(w, h)?;
    }
    Ok(())
}

fn check(args: CheckArgs) -> anyhow::Result<()> {
    let mut scene = Scene::load(&args.scene)?;
    apply_frames_and_size(&mut scene, args.frames, args.size.as_ref())?;
    if !(0.0..=100.0).contains(&args.max_differing_percent) {
        bail!(
            "--max-differing-percent must be between 0 and 100, got {}",
            args.max_differing_percent
        );
    }
    let tolerance = Tolerance {
        pixel_threshold: args.pixel_threshold,
        max_differing_fraction: args.max_differing_percent / 100.0,
    };
    let ctx = GpuContext::new()?;
    let report = check_scene(
        &ctx,
        &scene,
        &args.golden,
        tolerance,
        args.bless,
        !args.quiet,
    )?;
    println!("{report}");
    if !report.passed() {
        bail!(
            "{} of {} frames differ from the goldens in {}; actual and difference images are \
             beside each failing golden",
            report.failures(),
            report.frames.len(),
            args.golden.display()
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
        let scene = crate::bench::scaled_scene(base, size);
        crate::sim::data::check_limits(
            ctx,
            lattice_particle_count(&scene),
            crate::sim::params::Grid::for_scene(&scene),
        )?;
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("output folder {}", args.out.display()))?;
    let adapter = ctx.adapter_summary();
    let results = crate::bench::bench_sizes(ctx, base, sizes, args.warmup, args.steps, |r| {
        eprintln!(
            "bench: {} particles, {:.3} ms per step, {:.3e} particle-steps/s",
            r.particles,
            r.ms_per_step(),
            r.particle_steps_per_second()
        );
    })?;
    let largest = results.last().map(|r| r.particles as u64).unwrap_or(1);
    // Large enough to leave the caches; a copy of less measures cache bandwidth.
    let bandwidth = crate::bench::copy_bandwidth(ctx, (largest * 48).max(64 << 20));
    let table = crate::bench::sizes_markdown(&adapter, &results, bandwidth);
    let files = [
        crate::export::write_text(
            &args.out.join("sizes.csv"),
            &crate::bench::sizes_csv(&results),
        )?,
        crate::export::write_text(&args.out.join("sizes.md"), &table)?,
        crate::bench::write_sizes_plot(&args.out.join("sizes.png"), &adapter, &results)?,
    ];
    print!("{table}");
    for f in files {
        println!("wrote {}", f.display());
    }
    Ok(())
}

fn study(args: StudyArgs) -> anyhow::Result<()> {
    let study = match &args.study {
        Some(path) => crate::study::Study::load(path, args.quick)?,
        None => crate::study::Study::default_study(args.quick)?,
    };
    let ctx = GpuContext::new()?;
    let adapter = ctx.adapter_summary();
    eprintln!(
        "study {} ({} runs{}) on {adapter}",
        study.name,
        study.run_count(),
        if args.quick { ", quick" } else { "" }
    );
    let progress = crate::run::frame_progress(true, study.run_count() as u32);
    progress.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} run {pos}/{len} (ETA {eta}) {msg}",
        )
        .expect("valid template"),
    );
    let points = crate::study::run_study(&ctx, &study, |p| {
        let line = format!(
            "{} / {}: {:.2} s, {}",
            p.case,
            p.setting.label(),
            p.wall_seconds,
            match &p.unstable {
                Some(_) => "unstable".to_string(),
                None => p
                    .errors
                    .iter()
                    .map(|(n, v)| format!("{n} {v:.4e}"))
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        );
        // A hidden bar (no terminal) prints nothing, so say it plainly then.
        if progress.is_hidden() {
            eprintln!("{line}");
        } else {
            progress.println(line);
        }
        progress.inc(1);
    })?;
    progress.finish_and_clear();
    let files = crate::study::write_outputs(&args.out, &study, &adapter, &points)?;
    print!("{}", crate::study::markdown(&adapter, &points));
    print!("{}", crate::study::convergence_markdown(&study, &points));
    println!("\nwrote {} files in {}", files.len(), args.out.display());
    Ok(())
}

fn inspect(args: InspectArgs) -> anyhow::Result<()> {
    let particles = crate::export::vtk::read_vtu(&args.file)?;
    let n = particles.len().max(1) as f64;
    let (lo, hi, sum) = particles
        .iter()
        .fold((f32::MAX, 0.0f32, 0.0f64), |(lo, hi, sum), p| {
            (lo.min(p.density), hi.max(p.density), sum + p.density as f64)
        });
    let fastest = particles.iter().map(|p| p.speed()).fold(0.0f32, f32::max);
    let kinetic = crate::validation::energy::kinetic_energy(&particles);
    println!("file             {}", args.file.display());
    println!("particles        {}", particles.len());
    println!(
        "density          {lo:.2} .. {hi:.2} kg/m^3, mean {:.2}",
        sum / n
    );
    println!("largest speed    {fastest:.4} m/s");
    println!("kinetic energy   {kinetic:.4e} J/kg (mean per unit mass)");
    if let Some(path) = &args.scene {
        let scene = Scene::load(path)?;
        let rho0 = scene.material.rest_density;
        println!(
            "density / rho0   {:.4} .. {:.4}, mean {:.4}",
            lo / rho0,
            hi / rho0,
            sum / n / rho0 as f64
        );
        let (kinetic, potential) =
            crate::validation::energy::kinetic_and_potential(&scene, &particles);
        let compression = crate::validation::energy::internal_energy(&scene, &particles);
        println!(
            "energy           {:.5e} J/kg: kinetic {kinetic:.4e}, potential {potential:.5e}, compression {compression:.4e}",
            kinetic + potential + compression
        );
        if scene.effects.gravity.is_some() {
            let fill = crate::validation::hydrostatic::fill_height(&scene);
            let band = crate::validation::hydrostatic::DepthBand::measure(&scene, &particles, fill);
            println!("tank at rest     {band}");
        }
        let contact = crate::validation::WallContact::measure(&scene, &particles);
        println!(
            "at a wall        {:.2}% of particles within half a spacing (floor {:.2}%, side walls and lid {:.2}%)",
            100.0 * contact.any_wall,
            100.0 * contact.floor,
            100.0 * contact.sides_and_top
        );
    }
    Ok(())
}

fn validate(args: ValidateArgs) -> anyhow::Result<()> {
    use crate::bundled::{Source, VALIDATION_DATA, VALIDATION_SCENE};
    use std::path::Path;
    let scene = match &args.scene {
        Some(path) => Scene::load(path)?,
        None => Scene::load_from(Source::Bundled, Path::new(VALIDATION_SCENE))?,
    };
    let data = match &args.data {
        Some(path) => crate::validation::load_front_data(path)?,
        None => {
            crate::validation::load_front_data_from(Source::Bundled, Path::new(VALIDATION_DATA))?
        }
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("output folder {}", args.out.display()))?;
    let ctx = GpuContext::new()?;
    eprintln!("{} on {}", scene.source.display(), ctx.adapter_summary());
    let result = crate::validation::surge_front(&ctx, &scene, &data)?;
    let csv = args.out.join("martin_moyce.csv");
    crate::export::write_text(&csv, &result.samples_csv())?;
    let png = args.out.join("martin_moyce.png");
    result.write_plot(&png)?;
    let table = result.markdown();
    let md = args.out.join("martin_moyce.md");
    crate::export::write_text(&md, &table)?;
    println!("{table}");
    println!(
        "column a = {} m; wrote {}, {} and {}",
        result.a,
        csv.display(),
        png.display(),
        md.display()
    );
    Ok(())
}

fn info() -> anyhow::Result<()> {
    let ctx = GpuContext::new()?;
    let a = &ctx.adapter_info;
    println!("adapter   {}", a.name);
    println!("backend   {:?}", a.backend);
    println!("type      {:?}", a.device_type);
    println!("driver    {} {}", a.driver, a.driver_info);
    println!("features  {:?}", ctx.device.features());
    let l = &ctx.limits;
    println!("limits");
    println!(
        "  max_buffer_size                      {}",
        l.max_buffer_size
    );
    println!(
        "  max_storage_buffer_binding_size      {}",
        l.max_storage_buffer_binding_size
    );
    println!(
        "  max_storage_buffers_per_shader_stage {}",
        l.max_storage_buffers_per_shader_stage
    );
    println!(
        "  max_compute_workgroups_per_dimension {}",
        l.max_compute_workgroups_per_dimension
    );
    println!(
        "  max_compute_invocations_per_workgroup {}",
        l.max_compute_invocations_per_workgroup
    );
    println!(
        "  max_texture_dimension_2d             {}",
        l.max_texture_dimension_2d
    );
    Ok(())
}

fn bench(args: BenchArgs) -> anyhow::Result<()> {
    let scenes = if args.scenes.is_empty() {
        vec![Scene::default_scene()]
    } else {
        args.scenes
            .iter()
            .map(|p| Scene::load(p))
            .collect::<Result<Vec<_>, _>>()?
    };
    let ctx = GpuContext::new()?;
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
                lattice_particle_count(scene)
            );
            print!("{}", pass_cost_table(&ctx.adapter_summary(), &columns));
            println!();
        }
        return Ok(());
    }
    let mut results = Vec::new();
    for scene in &scenes {
        let variants = [
            (true, "grid", SimOptions::default()),
            (
                args.half_cells,
                "grid of h/2 cells",
                SimOptions {
                    cell_size: CellSize::HalfKernelRadius,
                    ..Default::default()
                },
            ),
            (
                args.arbitrary_order,
                "grid, arbitrary in-cell order",
                SimOptions {
                    cell_order: CellOrder::Arbitrary,
                    ..Default::default()
                },
            ),
        ];
        for (wanted, label, options) in variants {
            if wanted {
                eprintln!("bench: {} ({label})", scene.name);
                results.push(bench_scene(&ctx, scene, options, args.warmup, args.steps)?);
            }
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
