//! Throughput measurement: particle-steps per second of the simulation alone (no rendering, no
//! files), for the grid search and the all-pairs ablation, measured in one process.

use std::time::Instant;

use crate::error::Result;
use crate::gpu::GpuContext;
use crate::scene::Scene;
use crate::sim::{CellOrder, NeighbourSearch, SimOptions, Simulation};

#[derive(Debug, Clone)]
pub struct BenchResult {
    pub scene: String,
    pub particles: u32,
    pub search: NeighbourSearch,
    pub cell_order: CellOrder,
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
    search: NeighbourSearch,
    cell_order: CellOrder,
    warmup: u32,
    steps: u32,
) -> Result<BenchResult> {
    let mut sim = Simulation::new(ctx, scene, SimOptions { search, cell_order })?;
    sim.step(ctx, warmup);
    ctx.wait_idle();
    let start = Instant::now();
    sim.step(ctx, steps);
    ctx.wait_idle();
    Ok(BenchResult {
        scene: scene.name.clone(),
        particles: sim.particle_count(),
        search,
        cell_order,
        steps,
        seconds: start.elapsed().as_secs_f64(),
    })
}

fn label(r: &BenchResult) -> &'static str {
    match (r.search, r.cell_order) {
        (NeighbourSearch::AllPairs, _) => "all-pairs",
        (NeighbourSearch::Grid, CellOrder::ById) => "grid, cells by id",
        (NeighbourSearch::Grid, CellOrder::Arbitrary) => "grid, arbitrary in-cell order",
    }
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
            .find(|o| {
                o.scene == r.scene
                    && o.search == NeighbourSearch::Grid
                    && o.cell_order == CellOrder::ById
            })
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
/// viscosity method, and without gravity.
pub fn effect_variants(scene: &Scene) -> Vec<(String, Scene)> {
    use crate::scene::{ArtificialViscosity, MullerViscosity, Viscosity, XsphViscosity};
    let with = |label: &str, edit: &dyn Fn(&mut Scene)| {
        let mut s = scene.clone();
        edit(&mut s);
        (label.to_string(), s)
    };
    vec![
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
    ]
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
