//! `wgsph bench --sizes`: the dam break scaled to each particle count in the same tank, each
//! pass's bytes-per-particle floor against the adapter's copy bandwidth, as CSV, table and plot.

use super::*;

/// The scene at about `particles` particles in the same physical tank: the spacing scaled by
/// (N0 / N)^(1/3), the kernel radius keeping its ratio to it, and the step scaled with it so the
/// Courant number stays the same.
pub fn scaled_scene(base: &Scene, particles: u64) -> Scene {
    let n0 = base.fluid_particle_count().max(1) as f64;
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
        "scan" | "scan_single" | "scan_blocks" => 8.0 * cells_per_particle,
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
        crate::plot::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    })
}
