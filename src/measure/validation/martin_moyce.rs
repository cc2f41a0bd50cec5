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
use crate::sim::params::Particle;

/// How close to the floor a particle counts towards the front, and to the back wall towards the
/// residual column, over a: two spacings at the bundled a/10, and the same depth in metres at
/// every finer resolution, so that a refinement measures the same thing.
pub const MEASURE_BAND: f64 = 0.2;

/// At least this many spacings, so a coarser run's band holds two layers of particles: one layer
/// alone is not the tongue, and a fluid resting a little off the floor would leave it empty.
pub const MEASURE_BAND_MIN_SPACINGS: f64 = 2.0;

/// The depth of the front's and the column's bands in metres, for a column a wide at spacing s.
pub fn measure_band(a: f64, spacing: f64) -> f64 {
    (MEASURE_BAND * a).max(MEASURE_BAND_MIN_SPACINGS * spacing)
}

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
    /// How far the frame's fluid is compressed, by its densest 1%.
    pub compression: Compression,
}

/// How far a frame's fluid is compressed: the 99th percentile of rho / rho0, less 1, over every
/// particle and over the particles more than a kernel radius from every wall of the domain (a
/// periodic axis has none), where no boundary model's own density at the walls counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compression {
    pub every_particle: f64,
    /// NaN where no particle is that far from the walls.
    pub away_from_walls: f64,
}

impl Compression {
    pub fn of(scene: &Scene, particles: &[Particle]) -> Self {
        let rho0 = scene.material.rest_density as f64;
        let reach = scene.kernel_radius as f64;
        let (lo, hi) = (scene.domain.min, scene.domain.max);
        let away = |p: &Particle| {
            (0..3).all(|axis| {
                let x = p.position[axis] as f64;
                scene.periodic[axis] || (x - lo[axis] as f64 > reach && hi[axis] as f64 - x > reach)
            })
        };
        let ratio = |p: &Particle| p.density as f64 / rho0;
        Self {
            every_particle: percentile_99(particles.iter().map(ratio).collect()) - 1.0,
            away_from_walls: percentile_99(
                particles.iter().filter(|p| away(p)).map(ratio).collect(),
            ) - 1.0,
        }
    }

    /// The larger of each measure (a NaN gives way to a number).
    fn max(self, other: Self) -> Self {
        Self {
            every_particle: self.every_particle.max(other.every_particle),
            away_from_walls: self.away_from_walls.max(other.away_from_walls),
        }
    }
}

/// The 99th percentile, interpolated linearly between the sorted values' ranks (as NumPy's
/// default); NaN for no value.
fn percentile_99(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let rank = 0.99 * (values.len() - 1) as f64;
    let below = rank.floor() as usize;
    let above = (below + 1).min(values.len() - 1);
    values[below] + (rank - below as f64) * (values[above] - values[below])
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
    /// The same error with the measurements' clock origin fitted (see [`ClockFit`]).
    pub clock_fit: ClockFit,
    /// DFSPH: mean iterations per step of the divergence and the constant-density solves.
    pub dfsph_iterations: Option<(f64, f64)>,
}

/// The front compared with the measurements' clock shifted: the experiment's time origin is
/// the release, whose opening takes a time the simulation (released at once) does not spend,
/// so the measured fronts are compared at T - offset, with the one offset in
/// [0, [`ClockFit::MAX_OFFSET`]] that makes the RMS relative error least. The offset is reported
/// beside the error; it measures the front's course, not when it began.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockFit {
    /// The fitted offset in T (the simulation at T - offset is compared with the measurement at T).
    pub offset: f64,
    pub rms_relative_error: f64,
}

impl ClockFit {
    /// The largest offset tried, in T: under a fifth of the time the column's top would take to
    /// fall its height freely (T = 2 sqrt 2).
    pub const MAX_OFFSET: f64 = 0.5;
    /// The offsets tried are this far apart in T.
    const OFFSET_STEP: f64 = 0.001;

    fn fit(samples: &[SurgeSample], data: &[(f64, f64)]) -> ClockFit {
        let steps = (Self::MAX_OFFSET / Self::OFFSET_STEP).round() as usize;
        (0..=steps)
            .map(|k| {
                let offset = k as f64 * Self::OFFSET_STEP;
                let shifted: Vec<(f64, f64)> = data.iter().map(|&(t, z)| (t - offset, z)).collect();
                let rms = rms_relative(&compare(samples, &shifted));
                ClockFit {
                    offset,
                    rms_relative_error: rms,
                }
            })
            .min_by(|p, q| p.rms_relative_error.total_cmp(&q.rms_relative_error))
            .unwrap_or(ClockFit {
                offset: 0.0,
                rms_relative_error: f64::INFINITY,
            })
    }
}

/// (T, measured Z, simulated Z at T) for every measured point inside the simulated frames; the
/// front before the first frame is the column's face, Z = 1.
fn compare(samples: &[SurgeSample], data: &[(f64, f64)]) -> Vec<(f64, f64, f64)> {
    let mut points = Vec::new();
    for &(big_t, z) in data {
        let Some(i) = samples.iter().position(|p| p.big_t >= big_t) else {
            continue;
        };
        let (p, q) = if i == 0 {
            (
                SurgeSample {
                    t: 0.0,
                    big_t: 0.0,
                    front: 1.0,
                    ..samples[0]
                },
                samples[0],
            )
        } else {
            (samples[i - 1], samples[i])
        };
        let simulated = if big_t <= p.big_t {
            p.front
        } else {
            p.front + (q.front - p.front) * (big_t - p.big_t) / (q.big_t - p.big_t)
        };
        points.push((big_t, z, simulated));
    }
    points
}

fn rms_relative(points: &[(f64, f64, f64)]) -> f64 {
    if points.is_empty() {
        return f64::INFINITY;
    }
    (points
        .iter()
        .map(|(_, z, s)| ((s - z) / z).powi(2))
        .sum::<f64>()
        / points.len() as f64)
        .sqrt()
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
        let band = measure_band(a, s);
        let mut floor: Vec<f64> = particles
            .iter()
            .filter(|p| (p.position[1] as f64 - y0) < band)
            .map(|p| p.position[0] as f64 - x0)
            .collect();
        floor.sort_by(|a, b| b.total_cmp(a));
        let front = floor.get(2).or(floor.first()).copied().unwrap_or(0.0) + 0.5 * s;
        let height = particles
            .iter()
            .filter(|p| (p.position[0] as f64 - x0) < band)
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
            compression: Compression::of(scene, &particles),
        });
    }
    let points = compare(&samples, data);
    let rms = rms_relative(&points);
    let clock_fit = ClockFit::fit(&samples, data);
    Ok(SurgeComparison {
        a,
        particles: stepper.sim.particle_count(),
        steps: stepper.sim.steps_done(),
        samples,
        points,
        rms_relative_error: rms,
        clock_fit,
        dfsph_iterations: (solved.2 > 0.0).then(|| (solved.0 / solved.2, solved.1 / solved.2)),
    })
}

impl SurgeComparison {
    /// The most compressed frame's measures, each over the frames after the first (the
    /// initial state is not a solution).
    pub fn largest_compression(&self) -> Compression {
        let none = Compression {
            every_particle: f64::NAN,
            away_from_walls: f64::NAN,
        };
        self.samples
            .iter()
            .map(|s| s.compression)
            .fold(none, Compression::max)
    }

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
        out.push_str(&format!(
            "With the measurements' clock origin fitted (offset T = {:.3}): {:.2}%\n",
            self.clock_fit.offset,
            100.0 * self.clock_fit.rms_relative_error
        ));
        let compression = self.largest_compression();
        out.push_str(&format!(
            "Compression, the largest over the frames of the 99th percentile of rho / rho0 less 1: {:.2}% over every particle, {:.2}% over those more than a kernel radius from the walls\n",
            100.0 * compression.every_particle,
            100.0 * compression.away_from_walls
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
        crate::plot::write_canvas(path, WIDTH, HEIGHT, |root| {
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
            let offset = self.clock_fit.offset;
            chart
                .draw_series(
                    self.points
                        .iter()
                        .map(|&(t, z, _)| Circle::new((t - offset, z), 4, BLACK.stroke_width(1))),
                )?
                .label(format!(
                    "measured, clock origin fitted (T - {offset:.2}): RMS error {:.1}%",
                    100.0 * self.clock_fit.rms_relative_error
                ))
                .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.stroke_width(1)));
            crate::plot::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples_of(front: impl Fn(f64) -> f64) -> Vec<SurgeSample> {
        (1..=400)
            .map(|k| {
                let big_t = k as f64 * 0.01;
                SurgeSample {
                    t: big_t,
                    big_t,
                    front: front(big_t),
                    column: 2.0,
                    density_max: 1.0,
                    compression_mean: 0.0,
                    compression: Compression {
                        every_particle: 0.0,
                        away_from_walls: 0.0,
                    },
                }
            })
            .collect()
    }

    fn measured() -> Vec<(f64, f64)> {
        (1..=12)
            .map(|k| (0.3 * k as f64, 1.0 + 0.25 * k as f64))
            .collect()
    }

    fn particle_at(position: [f32; 3], density: f32) -> Particle {
        let mut p = Particle::new(0, position, [0.0; 3]);
        p.density = density;
        p
    }

    #[test]
    fn compression_is_the_99th_percentile_and_leaves_out_the_layer_at_the_walls() {
        // The bundled dam break: domain 0.6 x 0.4 x 0.15 m, kernel radius 0.025 m.
        let mut scene = Scene::default_scene();
        let rho0 = scene.material.rest_density;
        // 101 particles in the middle, rho0 (1 + k / 1000) for k = 0..=100, and 50 far denser
        // ones at the floor and 50 at a side wall (z), each within a kernel radius of it.
        let mut particles: Vec<Particle> = (0..=100)
            .map(|k| particle_at([0.3, 0.2, 0.075], rho0 * (1.0 + k as f32 / 1000.0)))
            .collect();
        particles.extend((0..50).map(|_| particle_at([0.3, 0.01, 0.075], 1.5 * rho0)));
        particles.extend((0..50).map(|_| particle_at([0.3, 0.2, 0.02], 1.5 * rho0)));
        let naive_99th = |mut ratios: Vec<f64>| {
            ratios.sort_by(f64::total_cmp);
            let rank = 0.99 * (ratios.len() - 1) as f64;
            let (i, f) = (rank.floor() as usize, rank.fract());
            ratios[i] * (1.0 - f) + ratios[(i + 1).min(ratios.len() - 1)] * f
        };
        let ratios = |ps: &[Particle]| -> Vec<f64> {
            ps.iter().map(|p| p.density as f64 / rho0 as f64).collect()
        };
        let measured = Compression::of(&scene, &particles);
        // Away from the walls: the middle's 99th percentile, k = 99 (rank 0.99 * 100).
        assert!(
            (measured.away_from_walls - 0.099).abs() < 1e-6,
            "{measured:?}"
        );
        assert!(
            (measured.away_from_walls - (naive_99th(ratios(&particles[..101])) - 1.0)).abs()
                < 1e-12
        );
        // Over every particle the walls' layer sets it.
        assert!((measured.every_particle - 0.5).abs() < 1e-6, "{measured:?}");
        assert!((measured.every_particle - (naive_99th(ratios(&particles)) - 1.0)).abs() < 1e-12);
        // A periodic z has no side walls: the particles by z = 0 count as away from them.
        scene.periodic[2] = true;
        let periodic = Compression::of(&scene, &particles);
        assert!(
            (periodic.away_from_walls - 0.5).abs() < 1e-6,
            "{periodic:?}"
        );
        // No particle away from the walls: no number, and the larger of two frames keeps the other's.
        let at_walls = Compression::of(&scene, &particles[101..151]);
        assert!(at_walls.away_from_walls.is_nan());
        assert_eq!(
            at_walls.max(measured).away_from_walls,
            measured.away_from_walls
        );
    }

    #[test]
    fn the_bands_are_a_fifth_of_the_column_and_at_least_two_spacings() {
        let a = 0.1;
        // a/10 and finer: the same depth in metres.
        for n in [10.0, 20.0, 40.0] {
            assert!((measure_band(a, a / n) - 0.02).abs() < 1e-12, "a/{n}");
        }
        // Coarser: two spacings, so the band still holds two layers.
        assert!((measure_band(a, a / 5.0) - 0.04).abs() < 1e-12);
        assert!((measure_band(a, a / 6.0) - 2.0 * a / 6.0).abs() < 1e-12);
    }

    #[test]
    fn a_front_early_by_a_fixed_time_fits_that_offset_with_no_error_left() {
        // The measured course is Z = 1 + T / 1.2; the simulated one reaches every Z 0.2 earlier.
        let samples = samples_of(|t| (1.0 + (t + 0.2) / 1.2).min(6.0));
        let data = measured();
        let raw = rms_relative(&compare(&samples, &data));
        let fit = ClockFit::fit(&samples, &data);
        assert!(raw > 0.03, "raw error {raw}");
        assert!((fit.offset - 0.2).abs() < 1.5e-3, "offset {}", fit.offset);
        assert!(fit.rms_relative_error < 1e-3, "{}", fit.rms_relative_error);
    }

    #[test]
    fn a_front_late_gets_no_offset_and_keeps_its_error() {
        // The simulation behind the measurements: no shift in [0, MAX_OFFSET] helps it.
        let samples = samples_of(|t| 1.0 + (t - 0.2).max(0.0) / 1.2);
        let data = measured();
        let fit = ClockFit::fit(&samples, &data);
        assert_eq!(fit.offset, 0.0);
        assert_eq!(
            fit.rms_relative_error,
            rms_relative(&compare(&samples, &data))
        );
    }
}
