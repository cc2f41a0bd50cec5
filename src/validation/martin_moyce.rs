//! The dam break against experiment: the collapse of a water column (Martin & Moyce 1952).
//!
//! The scene's first fluid block is the column, `a` wide (x) and `n^2 a` high; the surge front
//! Z = z / a (distance from the back wall) is compared with the measurements at
//! T = t sqrt(2 g / a), and the residual column height at the back wall is recorded.

use std::path::Path;

use crate::error::{Error, Result};
use crate::gpu::GpuContext;
use crate::run::FrameStepper;
use crate::scene::Scene;

/// One simulated output frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurgeSample {
    pub t: f64,
    /// t sqrt(2 g / a).
    pub big_t: f64,
    /// Front distance from the back wall over a.
    pub front: f64,
    /// Height of the fluid at the back wall over a.
    pub column: f64,
    /// The largest rho / rho0 of the frame.
    pub density_max: f64,
    /// The mean compression, mean over particles of max(rho / rho0 - 1, 0).
    pub compression_mean: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SurgeComparison {
    pub a: f64,
    pub particles: u32,
    pub steps: u64,
    pub samples: Vec<SurgeSample>,
    /// (T, measured Z, simulated Z interpolated at T).
    pub points: Vec<(f64, f64, f64)>,
    /// Root mean square of the relative error over the measured points.
    pub rms_relative_error: f64,
    /// DFSPH: mean iterations per step of the divergence and the constant-density solves.
    pub dfsph_iterations: Option<(f64, f64)>,
}

/// Reads a `T,Z` CSV (lines starting with '#' and the header are skipped).
pub fn load_front_data(path: &Path) -> Result<Vec<(f64, f64)>> {
    load_front_data_from(crate::bundled::Source::Files, path)
}

/// Reads a `T,Z` CSV from the file system or the bundled copies.
pub fn load_front_data_from(
    source: crate::bundled::Source,
    path: &Path,
) -> Result<Vec<(f64, f64)>> {
    let bad = |message: String| Error::SceneInvalid {
        path: path.to_path_buf(),
        key: "T,Z".into(),
        problem: message,
    };
    let text = source.read(path)?;
    let mut points = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with('T') {
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad(format!("line {}: {e}", n + 1)))?;
        if values.len() != 2 {
            return Err(bad(format!("line {}: expected two numbers", n + 1)));
        }
        points.push((values[0], values[1]));
    }
    Ok(points)
}

/// Runs the scene and measures the surge front and the residual column at every output frame.
pub fn surge_front(
    ctx: &GpuContext,
    scene: &Scene,
    data: &[(f64, f64)],
) -> Result<SurgeComparison> {
    let column = scene.fluids.first().ok_or_else(|| Error::SceneInvalid {
        path: scene.source.clone(),
        key: "fluid".into(),
        problem: "needs the water column as its first block".into(),
    })?;
    let a = column.region.size().x as f64;
    let g = scene.effects.gravity_vector().length() as f64;
    let s = scene.spacing as f64;
    let (x0, y0) = (scene.domain.min.x as f64, scene.domain.min.y as f64);
    // Frame by frame under the watchdog, as a run.
    let mut stepper = FrameStepper::new(ctx, scene)?;
    let mut samples = Vec::new();
    let rho0 = scene.material.rest_density as f64;
    // Iterations summed over steps: (divergence, density, steps).
    let mut solved = (0.0, 0.0, 0.0);
    while let Some((frame, stats)) = stepper.advance(ctx, scene)? {
        if let Some(d) = stats.dfsph {
            let n = d.steps as f64;
            solved.0 += d.divergence_iterations_mean * n;
            solved.1 += d.density_iterations_mean * n;
            solved.2 += n;
        }
        if frame == 0 {
            continue;
        }
        let t = frame as f64 / scene.frame_rate as f64;
        let particles = stepper.sim.read_particles(ctx)?;
        // The front: the third-farthest particle on the floor (a lone splash droplet is not the
        // front), plus its radius.
        let mut floor: Vec<f64> = particles
            .iter()
            .filter(|p| (p.position[1] as f64 - y0) < 2.0 * s)
            .map(|p| p.position[0] as f64 - x0)
            .collect();
        floor.sort_by(|a, b| b.total_cmp(a));
        let front = floor.get(2).or(floor.first()).copied().unwrap_or(0.0) + 0.5 * s;
        let height = particles
            .iter()
            .filter(|p| (p.position[0] as f64 - x0) < 2.0 * s)
            .map(|p| p.position[1] as f64 - y0)
            .fold(0.0, f64::max)
            + 0.5 * s;
        let ratios = particles.iter().map(|p| p.density as f64 / rho0);
        let density_max = ratios.clone().fold(0.0, f64::max);
        let compression_mean =
            ratios.map(|r| (r - 1.0).max(0.0)).sum::<f64>() / particles.len().max(1) as f64;
        samples.push(SurgeSample {
            t,
            big_t: t * (2.0 * g / a).sqrt(),
            front: front / a,
            column: height / a,
            density_max,
            compression_mean,
        });
    }
    let mut points = Vec::new();
    for &(big_t, z) in data {
        let Some(i) = samples.iter().position(|p| p.big_t >= big_t) else {
            continue;
        };
        let simulated = if i == 0 {
            samples[0].front
        } else {
            let (p, q) = (samples[i - 1], samples[i]);
            p.front + (q.front - p.front) * (big_t - p.big_t) / (q.big_t - p.big_t)
        };
        points.push((big_t, z, simulated));
    }
    let rms = if points.is_empty() {
        f64::INFINITY
    } else {
        (points
            .iter()
            .map(|(_, z, s)| ((s - z) / z).powi(2))
            .sum::<f64>()
            / points.len() as f64)
            .sqrt()
    };
    Ok(SurgeComparison {
        a,
        particles: stepper.sim.particle_count(),
        steps: stepper.sim.steps_done(),
        samples,
        points,
        rms_relative_error: rms,
        dfsph_iterations: (solved.2 > 0.0).then(|| (solved.0 / solved.2, solved.1 / solved.2)),
    })
}

impl SurgeComparison {
    /// `t,T,Z,H` for every frame.
    pub fn samples_csv(&self) -> String {
        let mut out = String::from("t,T,Z_front,H_column\n");
        for s in &self.samples {
            out.push_str(&format!(
                "{:.5},{:.4},{:.4},{:.4}\n",
                s.t, s.big_t, s.front, s.column
            ));
        }
        out
    }

    /// A markdown table of the measured points against the simulation.
    pub fn markdown(&self) -> String {
        let mut out = String::from(
            "| T | Z measured | Z simulated | relative error |\n|---:|---:|---:|---:|\n",
        );
        for (t, z, s) in &self.points {
            out.push_str(&format!(
                "| {t:.2} | {z:.2} | {s:.3} | {:+.1}% |\n",
                100.0 * (s - z) / z
            ));
        }
        out.push_str(&format!(
            "\nRMS relative error over {} points: {:.2}%\n",
            self.points.len(),
            100.0 * self.rms_relative_error
        ));
        out
    }

    /// The simulated front Z and residual column H against T beside the measured fronts,
    /// with a title, labelled axes and a legend, written as a PNG.
    pub fn write_plot(&self, path: &Path) -> Result<std::path::PathBuf> {
        use plotters::prelude::*;
        const WIDTH: u32 = 800;
        const HEIGHT: u32 = 560;
        let t_max = self
            .samples
            .iter()
            .map(|s| s.big_t)
            .chain(self.points.iter().map(|p| p.0))
            .fold(1.0, f64::max);
        let z_max = self
            .samples
            .iter()
            .map(|s| s.front.max(s.column))
            .chain(self.points.iter().map(|p| p.1))
            .fold(1.0, f64::max)
            * 1.05;
        crate::study::plot::write_canvas(path, WIDTH, HEIGHT, |root| {
            let mut chart = ChartBuilder::on(root)
                .caption(
                    format!(
                        "Dam break against Martin & Moyce (1952), {} particles: RMS front error {:.1}%",
                        self.particles,
                        100.0 * self.rms_relative_error
                    ),
                    ("sans-serif", 18),
                )
                .margin(16)
                .x_label_area_size(44)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0..t_max, 0.0..z_max)
                ?;
            chart
                .configure_mesh()
                .x_desc("T = t sqrt(2g/a) (dimensionless time)")
                .y_desc("distance / a (dimensionless)")
                .label_style(("sans-serif", 14))
                .draw()?;
            let blue = RGBColor(30, 90, 200);
            let orange = RGBColor(230, 130, 30);
            chart
                .draw_series(LineSeries::new(
                    self.samples.iter().map(|s| (s.big_t, s.front)),
                    blue.stroke_width(2),
                ))?
                .label("simulated surge front Z")
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], blue));
            chart
                .draw_series(LineSeries::new(
                    self.samples.iter().map(|s| (s.big_t, s.column)),
                    orange.stroke_width(2),
                ))?
                .label("simulated residual column H at the back wall")
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], orange));
            chart
                .draw_series(
                    self.points
                        .iter()
                        .map(|&(t, z, _)| Circle::new((t, z), 4, BLACK.filled())),
                )?
                .label("measured surge front Z (Martin & Moyce)")
                .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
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
}
