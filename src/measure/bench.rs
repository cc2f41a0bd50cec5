//! Throughput measurement: particle-steps per second of the simulation alone (no rendering, no
//! files), for the grid search and the all-pairs ablation, measured in one process.

use std::time::Instant;

use crate::error::Result;
use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::{CellOrder, CellSize, DensityWalk, NeighbourSearch, SimOptions, Simulation};

#[derive(Debug, Clone)]
pub struct BenchResult {
    pub scene: String,
    pub particles: u32,
    pub options: SimOptions,
    pub steps: u32,
    pub seconds: f64,
}

impl BenchResult {
    pub fn particle_steps_per_second(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.seconds.max(1e-9)
    }
}

/// Times `steps` steps after `warmup` untimed ones, waiting for the GPU at both ends.
pub fn bench_scene(
    ctx: &GpuContext,
    scene: &Scene,
    options: SimOptions,
    warmup: u32,
    steps: u32,
) -> Result<BenchResult> {
    let mut sim = Simulation::new(ctx, scene, options)?;
    sim.step(ctx, warmup);
    ctx.wait_idle();
    let start = Instant::now();
    sim.step(ctx, steps);
    ctx.wait_idle();
    Ok(BenchResult {
        scene: scene.name.clone(),
        particles: sim.particle_count(),
        options,
        steps,
        seconds: start.elapsed().as_secs_f64(),
    })
}

fn label(r: &BenchResult) -> String {
    let o = r.options;
    let mut label = match (o.search, o.cell_order, o.cell_size) {
        (NeighbourSearch::AllPairs, _, _) => "all-pairs",
        (NeighbourSearch::Grid, CellOrder::ById, CellSize::KernelRadius) => "grid, cells by id",
        (NeighbourSearch::Grid, CellOrder::ById, CellSize::HalfKernelRadius) => {
            "grid of h/2 cells, by id"
        }
        (NeighbourSearch::Grid, CellOrder::Arbitrary, _) => "grid, arbitrary in-cell order",
    }
    .to_string();
    match o.density_walk {
        DensityWalk::ForAdapter => {}
        DensityWalk::PerParticle => label.push_str(", per-particle walk"),
        DensityWalk::Shared => label.push_str(", shared walk"),
    }
    label
}

/// A markdown table of results, with the speed-up of the deterministic grid search over the
/// others of the same scene.
pub fn markdown_table(adapter: &str, results: &[BenchResult]) -> String {
    let mut out = format!("Adapter: {adapter}\n\n");
    out.push_str(
        "| scene | particles | search | steps | seconds | particle-steps/s | relative to grid by id |\n",
    );
    out.push_str("|---|---:|---|---:|---:|---:|---:|\n");
    for r in results {
        let relative = results
            .iter()
            .find(|o| o.scene == r.scene && o.options == SimOptions::default())
            .map(|o| {
                format!(
                    "{:.3}x",
                    r.particle_steps_per_second() / o.particle_steps_per_second()
                )
            })
            .unwrap_or_default();
        out.push_str(&format!(
            "| {} | {} | {} | {} | {:.3} | {:.3e} | {} |\n",
            r.scene,
            r.particles,
            label(r),
            r.steps,
            r.seconds,
            r.particle_steps_per_second(),
            relative
        ));
    }
    out
}

/// Time per step of each planned pass of a simulation.
#[derive(Debug, Clone)]
pub struct PassCosts {
    /// "timestamp queries" or "timed submissions".
    pub method: &'static str,
    /// (pass name, milliseconds per step).
    pub passes: Vec<(&'static str, f64)>,
}

impl PassCosts {
    pub fn total_ms(&self) -> f64 {
        self.passes.iter().map(|(_, ms)| ms).sum()
    }
}

/// Times each pass of `sim`'s plan, `repeats` times in a row: with timestamp queries between
/// the passes where the adapter has them, else by timing a submission of each pass alone.
pub fn pass_costs(ctx: &GpuContext, sim: &Simulation, repeats: u32) -> Result<PassCosts> {
    let kinds: Vec<_> = sim.plan.passes.iter().map(|p| p.kind).collect();
    let repeats = repeats.max(1);
    if ctx
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY)
    {
        let markers = kinds.len() as u32 + 1;
        let query_set = ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("pass timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: markers,
        });
        let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamp resolve"),
            size: markers as u64 * 8,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        // An empty compute pass that only writes a timestamp marks each boundary.
        let marker = |encoder: &mut wgpu::CommandEncoder, index: u32| {
            encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("timestamp"),
                timestamp_writes: Some(wgpu::ComputePassTimestampWrites {
                    query_set: &query_set,
                    beginning_of_pass_write_index: Some(index),
                    end_of_pass_write_index: None,
                }),
            });
        };
        sim.run_recorded(ctx, |encoder| {
            for (i, &kind) in kinds.iter().enumerate() {
                marker(encoder, i as u32);
                for _ in 0..repeats {
                    sim.record_pass(encoder, kind);
                }
            }
            marker(encoder, kinds.len() as u32);
            encoder.resolve_query_set(&query_set, 0..markers, &resolve, 0);
        });
        let ticks: Vec<u64> = crate::gpu::read_buffer_as(&ctx.device, &ctx.queue, &resolve)?;
        let period_ns = ctx.queue.get_timestamp_period() as f64;
        let passes = kinds
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let ns = ticks[i + 1].saturating_sub(ticks[i]) as f64 * period_ns;
                (k.name(), ns / 1e6 / repeats as f64)
            })
            .collect();
        Ok(PassCosts {
            method: "timestamp queries",
            passes,
        })
    } else {
        let passes = kinds
            .iter()
            .map(|&kind| {
                let start = Instant::now();
                sim.run_recorded(ctx, |encoder| {
                    for _ in 0..repeats {
                        sim.record_pass(encoder, kind);
                    }
                });
                (
                    kind.name(),
                    start.elapsed().as_secs_f64() * 1e3 / repeats as f64,
                )
            })
            .collect();
        Ok(PassCosts {
            method: "timed submissions",
            passes,
        })
    }
}

/// The scene with each optional effect varied: as written, without viscosity, with each
/// viscosity method, without gravity, and (WCSPH scenes) with each kind of wall.
pub fn effect_variants(scene: &Scene) -> Vec<(String, Scene)> {
    use crate::scene::{
        ArtificialViscosity, BoundaryMethod, BoundarySampling, DummyBoundary, ImpulseBoundary,
        MullerViscosity, ParticleBoundary, Slip, Viscosity, WallPressure, XsphViscosity,
    };
    let with = |label: &str, edit: &dyn Fn(&mut Scene)| {
        let mut s = scene.clone();
        edit(&mut s);
        (label.to_string(), s)
    };
    let mut variants = vec![
        with("no viscosity", &|s| s.effects.viscosity = None),
        with("muller (mu 0.5)", &|s| {
            s.effects.viscosity = Some(Viscosity::Muller(MullerViscosity { mu: 0.5 }))
        }),
        with("xsph (epsilon 0.05)", &|s| {
            s.effects.viscosity = Some(Viscosity::Xsph(XsphViscosity { epsilon: 0.05 }))
        }),
        with("artificial (alpha 0.1)", &|s| {
            s.effects.viscosity = Some(Viscosity::Artificial(ArtificialViscosity {
                alpha: 0.1,
                speed_of_sound: None,
            }))
        }),
        with("muller, no gravity", &|s| {
            s.effects.viscosity = Some(Viscosity::Muller(MullerViscosity { mu: 0.5 }));
            s.effects.gravity = None;
        }),
    ];
    if scene.effects.pressure.dfsph().is_some() {
        return variants;
    }
    let walls = |boundary: BoundaryMethod| move |s: &mut Scene| s.effects.boundary = boundary;
    let particles = |sampling| {
        BoundaryMethod::Particles(ParticleBoundary {
            friction: 0.0,
            volume_scale: None,
            sampling,
            pressure: Default::default(),
        })
    };
    let dummy = |slip, pressure| {
        BoundaryMethod::DummyParticles(DummyBoundary {
            slip,
            pressure,
            ..Default::default()
        })
    };
    if scene.obstacles.is_empty() {
        variants.push(with(
            "impulse walls",
            &walls(BoundaryMethod::Impulse(ImpulseBoundary {
                restitution: 0.3,
                wall_density_scale: None,
            })),
        ));
    }
    variants.extend([
        with("akinci walls", &walls(particles(BoundarySampling::Surface))),
        with(
            "lattice walls",
            &walls(particles(BoundarySampling::Lattice)),
        ),
        with(
            "dummy walls",
            &walls(dummy(Slip::Free, WallPressure::Conservative)),
        ),
        with(
            "dummy, extrapolated",
            &walls(dummy(Slip::Free, WallPressure::Extrapolated)),
        ),
        with(
            "dummy, no slip",
            &walls(dummy(Slip::No, WallPressure::Conservative)),
        ),
    ]);
    variants
}

/// A markdown table: one row per pass, one column per variant, milliseconds per step.
pub fn pass_cost_table(adapter: &str, columns: &[(String, PassCosts)]) -> String {
    let method = columns.first().map(|(_, c)| c.method).unwrap_or("");
    let mut out =
        format!("Adapter: {adapter}; per-pass time from {method}, ms per step\n\n| pass |");
    for (label, _) in columns {
        out.push_str(&format!(" {label} |"));
    }
    out.push_str("\n|---|");
    out.push_str(&"---:|".repeat(columns.len()));
    out.push('\n');
    let mut names: Vec<&str> = Vec::new();
    for (_, c) in columns {
        for (name, _) in &c.passes {
            if !names.contains(name) {
                names.push(name);
            }
        }
    }
    for name in names {
        out.push_str(&format!("| {name} |"));
        for (_, c) in columns {
            match c.passes.iter().find(|(n, _)| *n == name) {
                Some((_, ms)) => out.push_str(&format!(" {ms:.3} |")),
                None => out.push_str(" — |"),
            }
        }
        out.push('\n');
    }
    out.push_str("| **step** |");
    for (_, c) in columns {
        out.push_str(&format!(" **{:.3}** |", c.total_ms()));
    }
    out.push('\n');
    out
}

/// What a profiled run did (`wgsph bench --profile`), beside its pass times.
#[derive(Debug, Clone, Default)]
pub struct ProfiledRun {
    pub particles: u64,
    pub steps: u64,
    pub simulated_seconds: f64,
    /// From the first step to the last frame's end, the profile's read-back after each frame
    /// included.
    pub wall_seconds: f64,
    /// Frames the watchdog had retried with a smaller step.
    pub retries: u32,
    /// DFSPH: frames redone with every iteration recorded; iterations summed over the steps.
    pub redone_frames: u32,
    pub divergence_iterations: f64,
    pub density_iterations: f64,
    pub dfsph: bool,
}

impl ProfiledRun {
    pub fn add_frame(&mut self, stats: &crate::sim::FrameStats) {
        self.steps += stats.steps;
        if let Some(d) = &stats.dfsph {
            self.dfsph = true;
            self.divergence_iterations += d.divergence_iterations_mean * d.steps as f64;
            self.density_iterations += d.density_iterations_mean * d.steps as f64;
        }
    }
}

/// The profile as a markdown table: each label's compute passes per step, GPU time per step and
/// share, in the order the run first recorded them.
pub fn profile_table(
    adapter: &str,
    scene: &Scene,
    run: &ProfiledRun,
    profile: &crate::gpu::profile::PassProfile,
) -> String {
    let steps = run.steps.max(1) as f64;
    let total_ns = profile.total_nanoseconds();
    let mut out = format!(
        "### {} ({} particles): {:.3} s simulated in {} steps\n\n",
        scene.name, run.particles, run.simulated_seconds, run.steps
    );
    out.push_str(&format!(
        "Adapter: {adapter}. GPU time from a timestamp at the start and at the end of every \
         compute pass, stepped frame by frame under the watchdog as `wgsph run` steps it (no \
         outputs). Wall time {:.2} s ({:.1} s per simulated second), of which the passes' GPU \
         time {:.2} s; {} frames retried with a smaller step",
        run.wall_seconds,
        run.wall_seconds / run.simulated_seconds.max(1e-12),
        total_ns / 1e9,
        run.retries
    ));
    if run.dfsph {
        out.push_str(&format!(
            "; DFSPH iterations per step, mean: divergence {:.2}, density {:.2}; {} frames redone \
             with every iteration recorded",
            run.divergence_iterations / steps,
            run.density_iterations / steps,
            run.redone_frames
        ));
    }
    out.push_str(
        ".\n\n| pass | passes per step | ms per step | share of GPU time |\n|---|---:|---:|---:|\n",
    );
    for (label, time) in &profile.labels {
        out.push_str(&format!(
            "| {label} | {:.2} | {:.3} | {:.1}% |\n",
            time.passes as f64 / steps,
            time.nanoseconds / 1e6 / steps,
            100.0 * time.nanoseconds / total_ns.max(1e-12)
        ));
    }
    let passes: u64 = profile.labels.iter().map(|(_, t)| t.passes).sum();
    out.push_str(&format!(
        "| **all** | **{:.2}** | **{:.3}** | **100%** |\n",
        passes as f64 / steps,
        total_ns / 1e6 / steps
    ));
    out
}

/// The scene at about `particles` particles in the same physical tank: the spacing scaled by
/// (N0 / N)^(1/3), the kernel radius keeping its ratio to it, and the step scaled with it so the
/// Courant number stays the same.
pub fn scaled_scene(base: &Scene, particles: u64) -> Scene {
    let n0 = crate::sim::init::lattice_particle_count(base).max(1) as f64;
    let factor = (n0 / particles.max(1) as f64).cbrt() as f32;
    let mut scene = base.clone();
    let ratio = scene.kernel_radius / scene.spacing;
    scene.spacing *= factor;
    scene.kernel_radius = ratio * scene.spacing;
    scene.dt *= factor;
    scene
}

/// One size of the scaling benchmark.
#[derive(Debug, Clone)]
pub struct SizeResult {
    pub particles: u32,
    pub steps: u32,
    pub seconds: f64,
    /// Bytes of every buffer the plan allocates, over the particle count.
    pub bytes_per_particle: f64,
    pub passes: PassCosts,
    /// The least bytes each pass must move per particle (see `pass_floor_bytes`).
    pub floor_bytes: Vec<(&'static str, f64)>,
}

impl SizeResult {
    pub fn particle_steps_per_second(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.seconds.max(1e-9)
    }

    pub fn ms_per_step(&self) -> f64 {
        1e3 * self.seconds / self.steps.max(1) as f64
    }
}

/// The bytes a pass cannot avoid moving per particle if every neighbour's data came from cache:
/// its own reads and writes of per-particle (and per-cell, per particle) data. 48 B is one
/// `Particle`, 16 B one acceleration, 4 B a cell index or counter.
pub fn pass_floor_bytes(pass: &str, cells_per_particle: f64) -> f64 {
    match pass {
        // read the particle's position (the whole struct is fetched), write cell and rank
        "grid_count" => 48.0 + 8.0,
        // read and write each cell count, read and write the block sums (per cell)
        "scan" => 8.0 * cells_per_particle,
        // read particle, cell, rank and the cell start; write the particle
        "reorder" => 48.0 + 12.0 + 48.0,
        // read each cell's particles' ids and write them back in order, then write their
        // position and velocity texels
        "sort_cells" => 2.0 * 48.0 + 32.0,
        "copy" => 2.0 * 48.0,
        // read the sorted particle, write its position and velocity texels
        "neighbour_textures" => 48.0 + 32.0,
        // read the particle, write density and pressure into it and into its texel
        "density" => 48.0 + 48.0 + 16.0,
        "surface_normals" => 48.0 + 16.0,
        // read the particle, write its acceleration
        "forces" => 48.0 + 16.0,
        "time_step" => 0.0,
        // read the sorted particle and its acceleration, write the state and its cell and rank
        "integrate" => 48.0 + 16.0 + 48.0 + 8.0,
        _ => 0.0,
    }
}

/// Bytes per second of a plain GPU buffer copy of `bytes`, the reference the pass floors are
/// compared against (the adapter's usable memory bandwidth, as the copy engine sees it).
pub fn copy_bandwidth(ctx: &GpuContext, bytes: u64) -> f64 {
    let make = |label| {
        ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: bytes,
            usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    };
    let (a, b) = (make("bandwidth a"), make("bandwidth b"));
    let copies = 20;
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(&a, 0, &b, 0, bytes);
    ctx.queue.submit([encoder.finish()]);
    ctx.wait_idle();
    let start = Instant::now();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    for _ in 0..copies {
        encoder.copy_buffer_to_buffer(&a, 0, &b, 0, bytes);
    }
    ctx.queue.submit([encoder.finish()]);
    ctx.wait_idle();
    // A copy reads and writes every byte.
    2.0 * bytes as f64 * copies as f64 / start.elapsed().as_secs_f64()
}

/// Measures the scene scaled to each size: whole steps, then each pass.
pub fn bench_sizes(
    ctx: &GpuContext,
    base: &Scene,
    sizes: &[u64],
    warmup: u32,
    steps: u32,
    mut progress: impl FnMut(&SizeResult),
) -> Result<Vec<SizeResult>> {
    let mut results = Vec::new();
    for &size in sizes {
        let scene = scaled_scene(base, size);
        let mut sim = Simulation::new(ctx, &scene, SimOptions::default())?;
        sim.step(ctx, warmup);
        ctx.wait_idle();
        let start = Instant::now();
        sim.step(ctx, steps);
        ctx.wait_idle();
        let seconds = start.elapsed().as_secs_f64();
        pass_costs(ctx, &sim, 1)?;
        let passes = pass_costs(ctx, &sim, (steps / 5).max(1))?;
        let n = sim.particle_count() as f64;
        let cells_per_particle = sim.plan.grid.cell_count() as f64 / n.max(1.0);
        let floor_bytes = passes
            .passes
            .iter()
            .map(|(name, _)| (*name, pass_floor_bytes(name, cells_per_particle)))
            .collect();
        let result = SizeResult {
            particles: sim.particle_count(),
            steps,
            seconds,
            bytes_per_particle: sim.plan.total_buffer_bytes() as f64 / n.max(1.0),
            passes,
            floor_bytes,
        };
        progress(&result);
        results.push(result);
    }
    Ok(results)
}

/// `particles,steps,seconds,ms_per_step,particle_steps_per_second,bytes_per_particle,<pass>_ms...`
pub fn sizes_csv(results: &[SizeResult]) -> String {
    let names: Vec<&str> = results
        .first()
        .map(|r| r.passes.passes.iter().map(|(n, _)| *n).collect())
        .unwrap_or_default();
    let mut out = String::from(
        "particles,steps,seconds,ms_per_step,particle_steps_per_second,bytes_per_particle",
    );
    for n in &names {
        out.push_str(&format!(",{n}_ms"));
    }
    out.push('\n');
    for r in results {
        out.push_str(&format!(
            "{},{},{:.4},{:.4},{:.4e},{:.1}",
            r.particles,
            r.steps,
            r.seconds,
            r.ms_per_step(),
            r.particle_steps_per_second(),
            r.bytes_per_particle
        ));
        for (_, ms) in &r.passes.passes {
            out.push_str(&format!(",{ms:.4}"));
        }
        out.push('\n');
    }
    out
}

/// The size table, and per pass at the largest size: time, floor bytes per particle, and the
/// share of the copy bandwidth that floor reaches.
pub fn sizes_markdown(adapter: &str, results: &[SizeResult], copy_bytes_per_second: f64) -> String {
    let mut out = format!("Adapter: {adapter}\n\n| particles | steps | ms per step | particle-steps/s | ns per particle-step | bytes per particle (buffers) |\n|---:|---:|---:|---:|---:|---:|\n");
    for r in results {
        out.push_str(&format!(
            "| {} | {} | {:.3} | {:.3e} | {:.1} | {:.1} |\n",
            r.particles,
            r.steps,
            r.ms_per_step(),
            r.particle_steps_per_second(),
            1e9 / r.particle_steps_per_second(),
            r.bytes_per_particle
        ));
    }
    if let Some(r) = results.last() {
        out.push_str(&format!(
            "\nPer pass at {} particles ({}); copy bandwidth {:.2} GB/s:\n\n| pass | ms per step | floor bytes per particle | floor GB/s reached | share of copy bandwidth |\n|---|---:|---:|---:|---:|\n",
            r.particles,
            r.passes.method,
            copy_bytes_per_second / 1e9
        ));
        for ((name, ms), (_, floor)) in r.passes.passes.iter().zip(&r.floor_bytes) {
            let rate = floor * r.particles as f64 / (ms / 1e3).max(1e-12);
            out.push_str(&format!(
                "| {name} | {ms:.3} | {floor:.0} | {:.2} | {:.1}% |\n",
                rate / 1e9,
                100.0 * rate / copy_bytes_per_second
            ));
        }
        let floor: f64 = r.floor_bytes.iter().map(|(_, b)| b).sum();
        out.push_str(&format!(
            "\nA whole step must move at least {floor:.0} bytes per particle; at the copy bandwidth that is {:.3e} particle-steps/s, against the {:.3e} measured.\n",
            copy_bytes_per_second / floor.max(1.0),
            r.particle_steps_per_second()
        ));
    }
    out
}

/// Milliseconds per step against particle count, with the least-squares line through the
/// points: linear cost shows as points on the line.
pub fn write_sizes_plot(
    path: &std::path::Path,
    adapter: &str,
    results: &[SizeResult],
) -> Result<std::path::PathBuf> {
    use plotters::prelude::*;
    let xy: Vec<(f64, f64)> = results
        .iter()
        .map(|r| (r.particles as f64, r.ms_per_step()))
        .collect();
    let n = xy.len() as f64;
    let (sx, sy) = xy.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (sxx, sxy) = xy
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x * x, b + x * y));
    let slope = if n >= 2.0 {
        (n * sxy - sx * sy) / (n * sxx - sx * sx)
    } else {
        sy / sx.max(1e-12)
    };
    let intercept = if n >= 2.0 { (sy - slope * sx) / n } else { 0.0 };
    let x_max = xy.iter().map(|p| p.0).fold(1.0, f64::max) * 1.1;
    let y_max = xy.iter().map(|p| p.1).fold(1e-3, f64::max) * 1.2;
    let (width, height) = (960u32, 640u32);
    crate::plot::write_canvas(path, width, height, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("dam break: time per step against particles ({adapter})"),
                ("sans-serif", 18),
            )
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x_max, 0.0..y_max)?;
        chart
            .configure_mesh()
            .x_desc("particles")
            .y_desc("ms per step")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .label_style(("sans-serif", 14))
            .draw()?;
        chart
            .draw_series(LineSeries::new(
                [(0.0, intercept), (x_max, intercept + slope * x_max)],
                ShapeStyle::from(&RGBColor(230, 130, 30)).stroke_width(2),
            ))?
            .label(format!(
                "least squares: {:.2} ns per particle {:+.2} ms",
                slope * 1e6,
                intercept
            ))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RGBColor(230, 130, 30)));
        chart.draw_series(results.iter().map(|r| {
            EmptyElement::at((r.particles as f64, r.ms_per_step()))
                + Circle::new((0, 0), 5, RGBColor(30, 90, 200).filled())
                + Text::new(
                    format!("{:.2e} p-steps/s", r.particle_steps_per_second()),
                    (8, -14),
                    ("sans-serif", 13),
                )
        }))?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .label_font(("sans-serif", 13))
            .draw()?;
        Ok(())
    })
}

/// The neighbour-search variants `wgsph bench` times: the default grid, and on request the grid
/// of half-kernel-radius cells, the grid without the in-cell sort by id, and density's walk that
/// the adapter does not take by default (`DensityWalk`; `shared_by_default` says which that is).
pub fn search_variants(
    half_cells: bool,
    arbitrary_order: bool,
    other_walk: bool,
    shared_by_default: bool,
) -> Vec<(&'static str, SimOptions)> {
    let mut variants = vec![("grid", SimOptions::default())];
    if half_cells {
        variants.push((
            "grid of h/2 cells",
            SimOptions {
                cell_size: crate::sim::CellSize::HalfKernelRadius,
                ..Default::default()
            },
        ));
    }
    if arbitrary_order {
        variants.push((
            "grid, arbitrary in-cell order",
            SimOptions {
                cell_order: crate::sim::CellOrder::Arbitrary,
                ..Default::default()
            },
        ));
    }
    if other_walk {
        let (label, density_walk) = if shared_by_default {
            ("grid, per-particle walk", DensityWalk::PerParticle)
        } else {
            ("grid, shared walk", DensityWalk::Shared)
        };
        variants.push((
            label,
            SimOptions {
                density_walk,
                ..Default::default()
            },
        ));
    }
    variants
}
