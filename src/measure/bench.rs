//! Throughput measurement: particle-steps per second of the simulation alone (no rendering, no
//! files), for the grid search and the all-pairs ablation, measured in one process.

use std::time::Instant;

use crate::error::Result;
use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::{CellOrder, CellSize, DensityWalk, NeighbourSearch, SimOptions, Simulation};

mod sizes;

pub use sizes::*;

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
    /// "timestamps at each pass's start and end" or "timed submissions".
    pub method: &'static str,
    /// (pass name, milliseconds per step).
    pub passes: Vec<(&'static str, f64)>,
}

impl PassCosts {
    pub fn total_ms(&self) -> f64 {
        self.passes.iter().map(|(_, ms)| ms).sum()
    }
}

/// Times each pass of `sim`'s plan, `repeats` times in a row: with timestamps at each compute
/// pass's start and end where the adapter has them (rows by pass label), else by timing a
/// submission of each pass alone.
pub fn pass_costs(ctx: &GpuContext, sim: &Simulation, repeats: u32) -> Result<PassCosts> {
    let kinds: Vec<_> = sim.plan.passes.iter().map(|p| p.kind).collect();
    let repeats = repeats.max(1);
    if ctx
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY)
    {
        // Each compute pass timed from a timestamp at its own start to one at its end, as
        // `--profile` times a run: timestamps in empty passes between the passes were seen to
        // miss most of a pass's time on lavapipe.
        crate::gpu::profile::start(ctx)?;
        sim.run_recorded(ctx, |encoder| {
            for &kind in &kinds {
                for _ in 0..repeats {
                    sim.record_pass(encoder, kind);
                }
            }
        });
        let profile = crate::gpu::profile::finish(ctx)?.unwrap_or_default();
        let passes = profile
            .labels
            .iter()
            .map(|(label, time)| (*label, time.nanoseconds / 1e6 / repeats as f64))
            .collect();
        Ok(PassCosts {
            method: "timestamps at each pass's start and end",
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
