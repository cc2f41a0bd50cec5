//! The error measures a study case can use, each against a known answer.

use std::time::Instant;

use serde::Deserialize;

use crate::error::Result;
use crate::gpu::GpuContext;
use crate::measure::validation::energy::total_energy;
use crate::measure::validation::{surge_front, HydrostaticState};
use crate::reference::ReferenceSolver;
use crate::run::FrameStepper;
use crate::scene::Scene;
use crate::sim::params::Grid;
use crate::sim::{boundary, SimOptions, Simulation};

use super::Case;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// A tank at rest, over every particle between 15% and 85% of the depth (no wall band left
    /// out): |pressure-depth slope / rho0 g - 1| averaged over the last quarter second (or
    /// quarter of the frames) and the largest density deviation from the median.
    Hydrostatic,
    /// The dam break's surge front against measurements (Martin & Moyce): RMS relative error,
    /// and the same with the measurements' clock origin fitted (the offset is a note).
    DamBreakFront,
    /// A closed box: the largest |E(t) - E(0)| / E(0) of the total energy (kinetic, potential,
    /// compression) over the frames.
    EnergyDrift,
    /// GPU float32 against the CPU float64 reference over `steps` fixed steps from the same
    /// lattice: the largest distance between the two trajectories, over the spacing.
    ReferenceDivergence,
    /// A piston wavemaker flume: the mean wave height at the gauges two to three wavelengths
    /// from the paddle against Biesel's, |H / H_Biesel - 1|.
    WaveHeight,
}

impl Measure {
    pub fn name(self) -> &'static str {
        match self {
            Measure::Hydrostatic => "hydrostatic",
            Measure::DamBreakFront => "dam_break_front",
            Measure::EnergyDrift => "energy_drift",
            Measure::ReferenceDivergence => "reference_divergence",
            Measure::WaveHeight => "wave_height",
        }
    }

    /// The errors it reports, the one the Pareto front is drawn for first.
    pub fn error_names(self) -> &'static [&'static str] {
        match self {
            Measure::Hydrostatic => &["pressure_slope_error", "density_deviation"],
            Measure::DamBreakFront => &["front_rms_error", "front_rms_error_clock_fitted"],
            Measure::EnergyDrift => &["energy_drift"],
            Measure::ReferenceDivergence => &["divergence_over_spacing"],
            Measure::WaveHeight => &["wave_height_error"],
        }
    }
}

/// What one measured run gives.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The wall time the point stands for, when not the whole measurement's (the f32 run
    /// without its f64 reference).
    pub timed_seconds: Option<f64>,
    pub particles: u32,
    pub steps: u64,
    pub errors: Vec<(&'static str, f64)>,
    pub notes: Vec<(String, f64)>,
}

/// How the notes holding a dam-break run's simulated front Z at each measured time begin.
const FRONT_NOTE_PREFIX: &str = "front_at_T_";

/// The note that holds a dam-break run's simulated front Z at measured time T.
pub fn front_note(t: f64) -> String {
    format!("{FRONT_NOTE_PREFIX}{t:.3}")
}

/// How far apart two dam-break runs' fronts are: the RMS relative difference of the simulated
/// Z at the measured times both runs hold, relative to `fine`'s (None when they share none).
pub fn front_difference(coarse: &super::Point, fine: &super::Point) -> Option<f64> {
    let fronts = |p: &super::Point| -> Vec<(String, f64)> {
        p.notes
            .iter()
            .filter(|(n, _)| n.starts_with(FRONT_NOTE_PREFIX))
            .cloned()
            .collect()
    };
    let fine_fronts = fronts(fine);
    let squares: Vec<f64> = fronts(coarse)
        .iter()
        .filter_map(|(name, z)| {
            let (_, zf) = fine_fronts.iter().find(|(n, _)| n == name)?;
            Some(((z - zf) / zf).powi(2))
        })
        .collect();
    (!squares.is_empty()).then(|| (squares.iter().sum::<f64>() / squares.len() as f64).sqrt())
}

pub fn measure(ctx: &GpuContext, case: &Case, scene: &Scene) -> Result<Measured> {
    match case.measure {
        Measure::Hydrostatic => hydrostatic(ctx, scene),
        Measure::DamBreakFront => {
            let data = case.data.as_deref().unwrap_or_default();
            let result = surge_front(ctx, scene, data)?;
            // The residual column at the back wall, H / a, beside the front: where it was
            // when the front reached the far wall's last measured point, and at the end.
            let last = result.samples.last();
            let compression = result.largest_compression();
            Ok(Measured {
                timed_seconds: None,
                particles: result.particles,
                steps: result.steps,
                errors: vec![
                    ("front_rms_error", result.rms_relative_error),
                    (
                        "front_rms_error_clock_fitted",
                        result.clock_fit.rms_relative_error,
                    ),
                ],
                notes: [
                    ("clock_offset".to_string(), result.clock_fit.offset),
                    (
                        "final_front".to_string(),
                        last.map_or(f64::NAN, |s| s.front),
                    ),
                    (
                        "final_column".to_string(),
                        last.map_or(f64::NAN, |s| s.column),
                    ),
                    // How far the fluid was compressed (the most compressed frame's 99th
                    // percentile of rho / rho0, less 1), and away from the walls.
                    ("compression".to_string(), compression.every_particle),
                    (
                        "compression_away_from_walls".to_string(),
                        compression.away_from_walls,
                    ),
                ]
                .into_iter()
                // The simulated front at each measured time, for the runs' self-convergence.
                .chain(result.points.iter().map(|&(t, _, z)| (front_note(t), z)))
                .collect(),
            })
        }
        Measure::EnergyDrift => energy_drift(ctx, scene),
        Measure::ReferenceDivergence => reference_divergence(ctx, scene, case.steps),
        Measure::WaveHeight => wave_height(ctx, scene),
    }
}

fn wave_height(ctx: &GpuContext, scene: &Scene) -> Result<Measured> {
    use crate::measure::validation::wavemaker::{run_flume, Flume};
    let progress = indicatif::ProgressBar::hidden();
    let (flume, steps) = run_flume(ctx, scene, Flume::of(scene)?, &progress)?;
    Ok(Measured {
        timed_seconds: None,
        particles: flume.particles,
        steps,
        errors: vec![("wave_height_error", flume.relative_error().abs())],
        notes: vec![
            ("wave_height".to_string(), flume.compared_height()),
            ("biesel_height".to_string(), flume.flume.theory_height()),
        ],
    })
}

fn hydrostatic(ctx: &GpuContext, scene: &Scene) -> Result<Measured> {
    let from_time = (scene.duration as f64 - 0.25).max(0.75 * scene.duration as f64);
    let mut stepper = FrameStepper::new(ctx, scene)?;
    let (mut slopes, mut deviation) = (Vec::new(), 0.0f64);
    while let Some((frame, _)) = stepper.advance(ctx, scene)? {
        let t = frame as f64 / scene.frame_rate as f64;
        if frame == 0 || t < from_time - 1e-9 {
            continue;
        }
        let state = HydrostaticState::measure(scene, &stepper.sim.read_particles(ctx)?);
        slopes.push(state.band.slope_ratio);
        deviation = deviation.max(state.band.density_spread);
    }
    let slope = slopes.iter().sum::<f64>() / slopes.len().max(1) as f64;
    Ok(Measured {
        timed_seconds: None,
        particles: stepper.sim.particle_count(),
        steps: stepper.sim.steps_done(),
        errors: vec![
            ("pressure_slope_error", (slope - 1.0).abs()),
            ("density_deviation", deviation),
        ],
        notes: vec![("mean_slope".to_string(), slope)],
    })
}

fn energy_drift(ctx: &GpuContext, scene: &Scene) -> Result<Measured> {
    let mut stepper = FrameStepper::new(ctx, scene)?;
    let (mut initial, mut drift) = (None, 0.0f64);
    while stepper.advance(ctx, scene)?.is_some() {
        let energy = total_energy(scene, &stepper.sim.read_particles(ctx)?);
        let e0 = *initial.get_or_insert(energy);
        drift = drift.max((energy - e0).abs() / e0.abs().max(1e-12));
    }
    Ok(Measured {
        timed_seconds: None,
        particles: stepper.sim.particle_count(),
        steps: stepper.sim.steps_done(),
        errors: vec![("energy_drift", drift)],
        notes: vec![],
    })
}

/// Fixed steps only: the reference has no adaptive clock, so an adaptive scene is run at its
/// largest step.
fn reference_divergence(ctx: &GpuContext, scene: &Scene, steps: u32) -> Result<Measured> {
    let mut scene = scene.clone();
    scene.adaptive = None;
    let mut sim = Simulation::new(ctx, &scene, SimOptions::default())?;
    let initial = sim.read_particles(ctx)?;
    let mut reference = ReferenceSolver::new(sim.params, sim.plan.specialisation, &initial);
    if let Some(samples) = boundary::boundary_samples(&scene, Grid::for_scene(&scene)) {
        reference = reference.with_boundary(&samples);
    }
    let gpu_start = Instant::now();
    sim.prime(ctx);
    sim.step(ctx, steps);
    let mut gpu = sim.read_particles(ctx)?;
    let gpu_seconds = gpu_start.elapsed().as_secs_f64();
    let cpu_start = Instant::now();
    reference.prime();
    for _ in 0..steps {
        reference.step();
    }
    let cpu_seconds = cpu_start.elapsed().as_secs_f64();
    gpu.sort_by_key(|p| p.id);
    let mut cpu = reference.particles.clone();
    cpu.sort_by_key(|p| p.id);
    let worst = gpu
        .iter()
        .zip(&cpu)
        .map(|(g, r)| (glam::Vec3::from(g.position).as_dvec3() - r.position).length())
        .fold(0.0f64, |a, b| if b.is_nan() { f64::NAN } else { a.max(b) });
    Ok(Measured {
        timed_seconds: Some(gpu_seconds),
        particles: sim.particle_count(),
        steps: steps as u64,
        errors: vec![("divergence_over_spacing", worst / scene.spacing as f64)],
        notes: vec![
            ("gpu_f32_seconds".to_string(), gpu_seconds),
            ("cpu_f64_reference_seconds".to_string(), cpu_seconds),
        ],
    })
}
