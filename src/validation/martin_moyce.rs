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
    let bad = |message: String| Error::SceneInvalid {
        path: path.to_path_buf(),
        key: "T,Z".into(),
        problem: message,
    };
    let text = std::fs::read_to_string(path).map_err(|reason| Error::SceneRead {
        path: path.to_path_buf(),
        reason,
    })?;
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

    /// A plot without text (axes explained in the caption): T from 0 to 4 across, Z (front,
    /// blue line; measurements, black squares) and H (column height, orange line) from 0 to 5
    /// up, with a grid line at every unit.
    pub fn plot_rgba(&self, width: u32, height: u32) -> Vec<u8> {
        let (w, h) = (width as i64, height as i64);
        let mut img = vec![255u8; (width * height * 4) as usize];
        let margin = 30i64;
        let (t_max, z_max) = (4.0, 5.0);
        let to_px = |t: f64, z: f64| {
            let x = margin + ((t / t_max) * (w - 2 * margin) as f64) as i64;
            let y = h - margin - ((z / z_max) * (h - 2 * margin) as f64) as i64;
            (x, y)
        };
        let mut put = |x: i64, y: i64, c: [u8; 3]| {
            if x >= 0 && y >= 0 && x < w && y < h {
                let i = ((y * w + x) * 4) as usize;
                img[i..i + 3].copy_from_slice(&c);
            }
        };
        let grey = [215, 215, 215];
        for k in 0..=4 {
            let (x, _) = to_px(k as f64, 0.0);
            for y in margin..=h - margin {
                put(x, y, grey);
            }
        }
        for k in 0..=5 {
            let (_, y) = to_px(0.0, k as f64);
            for x in margin..=w - margin {
                put(x, y, grey);
            }
        }
        let axis = [60, 60, 60];
        for x in margin..=w - margin {
            put(x, h - margin, axis);
        }
        for y in margin..=h - margin {
            put(margin, y, axis);
        }
        let mut line = |values: &dyn Fn(&SurgeSample) -> f64, c: [u8; 3]| {
            for pair in self.samples.windows(2) {
                let (x0, y0) = to_px(pair[0].big_t, values(&pair[0]));
                let (x1, y1) = to_px(pair[1].big_t, values(&pair[1]));
                let n = (x1 - x0).abs().max((y1 - y0).abs()).max(1);
                for k in 0..=n {
                    let x = x0 + (x1 - x0) * k / n;
                    let y = y0 + (y1 - y0) * k / n;
                    if x > w - margin || y < margin {
                        continue;
                    }
                    for d in -1..=1 {
                        put(x, y + d, c);
                        put(x + d, y, c);
                    }
                }
            }
        };
        line(&|s| s.front, [30, 90, 200]);
        line(&|s| s.column, [230, 130, 30]);
        for &(t, z, _) in &self.points {
            let (x, y) = to_px(t, z);
            for dy in -3..=3 {
                for dx in -3..=3 {
                    put(x + dx, y + dy, [0, 0, 0]);
                }
            }
        }
        img
    }
}
