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
