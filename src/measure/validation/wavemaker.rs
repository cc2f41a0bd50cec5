//! The piston wavemaker against linear theory: the wave height its gauges measure against
//! Biesel's transfer function for a piston, H / S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)
//! (Dean & Dalrymple), k from the dispersion relation w^2 = g k tanh kh.
//!
//! A flume scene has one solid on a piston path (its first) and height gauges. The height at a
//! gauge is the first harmonic of its surface elevation at the paddle's frequency, fitted over
//! whole periods between the arrival of the fully ramped waves and the return of the first
//! reflection from the far end, so that neither the ramp nor a reflection enters it. The gauges
//! two to three wavelengths from the paddle are compared.

use std::path::Path;

use glam::DVec3;

use crate::error::{Error, Result};
use crate::scene::motion::Motion;
use crate::scene::{ProbeKind, Scene};

/// The gauges compared stand this many wavelengths from the paddle.
pub const GAUGE_WAVELENGTHS: (f64, f64) = (2.0, 3.0);

/// The wave number k (rad/m) of waves of angular frequency `omega` on water `depth` deep,
/// from w^2 = g k tanh kh by Newton's method.
pub fn wave_number(omega: f64, gravity: f64, depth: f64) -> f64 {
    let target = omega * omega * depth / gravity;
    // kh: the deep-water value is a start from above, where the iteration is monotone.
    let mut kh = target.max(target.sqrt());
    for _ in 0..50 {
        let t = kh.tanh();
        let f = kh * t - target;
        let slope = t + kh * (1.0 - t * t);
        let step = f / slope;
        kh -= step;
        if step.abs() < 1e-14 * kh {
            break;
        }
    }
    kh / depth
}

/// Biesel's wave height over stroke for a piston, at relative depth kh.
pub fn piston_height_ratio(kh: f64) -> f64 {
    let two = 2.0 * kh;
    2.0 * (two.cosh() - 1.0) / (two.sinh() + two)
}

/// The group velocity, m/s, of waves of wave number `k` on water `depth` deep.
pub fn group_velocity(omega: f64, k: f64, depth: f64) -> f64 {
    let two = 2.0 * k * depth;
    0.5 * (omega / k) * (1.0 + two / two.sinh())
}

/// What a flume scene's wavemaker is, read from the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Flume {
    /// The full stroke S, m.
    pub stroke: f64,
    pub period: f64,
    /// The ramp's length, s.
    pub ramp: f64,
    /// The still water depth h, m: the top of the first fluid block over the floor.
    pub depth: f64,
    pub gravity: f64,
    /// The horizontal unit direction the waves run in (the piston's axis, towards the water).
    pub direction: DVec3,
    /// Where the paddle's face stands at rest along `direction`, m.
    pub paddle: f64,
    /// Where the far end wall stands along `direction`, m.
    pub far_wall: f64,
    /// The height gauges: (name, place along `direction`, column in the probe rows).
    pub gauges: Vec<(String, f64, usize)>,
}

impl Flume {
    pub fn of(scene: &Scene) -> Result<Self> {
        let invalid = |key: &str, problem: &str| Error::SceneInvalid {
            path: scene.source.clone(),
            key: key.into(),
            problem: problem.into(),
        };
        let piston = scene
            .solids
            .iter()
            .enumerate()
            .find_map(|(i, s)| match &s.motion {
                Some(Motion::Oscillation {
                    rotates: false,
                    axis,
                    amplitude,
                    omega,
                    ramp,
                    ..
                }) => Some((i, s, *axis, *amplitude, *omega, *ramp)),
                _ => None,
            });
        let Some((index, solid, axis, amplitude, omega, ramp)) = piston else {
            return Err(invalid(
                "solid.motion",
                "names no piston: the wavemaker validation needs a solid with kind = \"piston\"",
            ));
        };
        let up = DVec3::Y;
        let horizontal = axis - up * axis.dot(up);
        if horizontal.length() < 0.99 {
            return Err(invalid(
                &format!("solid[{index}].motion.axis"),
                "is not horizontal: the wavemaker validation needs a piston moving along x or z",
            ));
        }
        let fluid = scene
            .fluids
            .first()
            .ok_or_else(|| invalid("fluid", "is missing: the flume needs its water"))?;
        let centre = |min: glam::Vec3, max: glam::Vec3| (0.5 * (min + max)).as_dvec3();
        let water = centre(fluid.region.min, fluid.region.max);
        let paddle_centre = centre(solid.bounds.min, solid.bounds.max);
        let direction = if (water - paddle_centre).dot(horizontal) >= 0.0 {
            horizontal.normalize()
        } else {
            -horizontal.normalize()
        };
        let along = |p: DVec3| p.dot(direction);
        let extent = |min: glam::Vec3, max: glam::Vec3| {
            let (a, b) = (along(min.as_dvec3()), along(max.as_dvec3()));
            (a.min(b), a.max(b))
        };
        let paddle = extent(solid.bounds.min, solid.bounds.max).1;
        let far_wall = extent(scene.domain.min, scene.domain.max).1;
        let mut gauges = Vec::new();
        let mut column = 0;
        for probe in scene.probes.iter().flat_map(|p| p.probes.iter()) {
            if let ProbeKind::Height { x, z } = probe.kind {
                gauges.push((
                    probe.name.clone(),
                    along(DVec3::new(x as f64, 0.0, z as f64)),
                    column,
                ));
            }
            column += probe.kind.columns();
        }
        if gauges.is_empty() {
            return Err(invalid(
                "probes.probe",
                "holds no height gauge: the wavemaker validation measures the waves with kind = \"height\" gauges",
            ));
        }
        let gravity = scene
            .effects
            .gravity
            .as_ref()
            .map(|g| glam::Vec3::from(g.acceleration).length() as f64)
            .unwrap_or(0.0);
        if gravity <= 0.0 {
            return Err(invalid("gravity", "is missing: waves need gravity"));
        }
        Ok(Self {
            stroke: 2.0 * amplitude,
            period: std::f64::consts::TAU / omega,
            ramp,
            depth: (fluid.region.max.y - scene.domain.min.y) as f64,
            gravity,
            direction,
            paddle,
            far_wall,
            gauges,
        })
    }

    pub fn omega(&self) -> f64 {
        std::f64::consts::TAU / self.period
    }

    pub fn wave_number(&self) -> f64 {
        wave_number(self.omega(), self.gravity, self.depth)
    }

    pub fn wavelength(&self) -> f64 {
        std::f64::consts::TAU / self.wave_number()
    }

    /// Biesel's wave height, m.
    pub fn theory_height(&self) -> f64 {
        self.stroke * piston_height_ratio(self.wave_number() * self.depth)
    }

    /// The window, s, over which a gauge `distance` from the paddle sees the fully ramped waves
    /// and no reflection: from the ramp's end plus the travel at the group velocity plus one
    /// period for the group's front, to the return of a reflection from the far wall.
    pub fn window(&self, distance: f64) -> (f64, f64) {
        let k = self.wave_number();
        let cg = group_velocity(self.omega(), k, self.depth);
        let start = self.ramp + distance / cg + self.period;
        let reflected = (2.0 * (self.far_wall - self.paddle) - distance) / cg;
        (start, reflected)
    }
}

/// One gauge's measured wave against theory.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeHeight {
    pub name: String,
    /// From the paddle's face, m.
    pub distance: f64,
    /// The fitted window, s (whole periods).
    pub window: (f64, f64),
    pub periods: u32,
    /// Twice the first harmonic's amplitude, m.
    pub height: f64,
    /// The mean crest-to-trough height of the zero-up-crossing waves in the window, m.
    pub crest_to_trough: f64,
    /// Two to three wavelengths from the paddle: compared with Biesel's height.
    pub compared: bool,
    /// (t, elevation over the still level, m), for the plot.
    pub series: Vec<(f64, f64)>,
}

/// A flume's gauges against Biesel's height.
#[derive(Debug, Clone, PartialEq)]
pub struct WavemakerComparison {
    pub scene: String,
    pub flume: Flume,
    pub particles: u32,
    /// Every gauge whose window holds a whole period, the compared ones among them.
    pub gauges: Vec<GaugeHeight>,
}

impl WavemakerComparison {
    /// Measures the gauges from the probe samples (time, values) of a run.
    pub fn measure(
        scene: &Scene,
        flume: Flume,
        particles: u32,
        rows: &[(f64, Vec<f64>)],
    ) -> Result<Self> {
        let wavelength = flume.wavelength();
        let omega = flume.omega();
        let mut gauges = Vec::new();
        let last_time = rows.last().map(|r| r.0).unwrap_or(0.0);
        for (name, place, column) in &flume.gauges {
            let distance = place - flume.paddle;
            let reach = distance / wavelength;
            let compared = (GAUGE_WAVELENGTHS.0..=GAUGE_WAVELENGTHS.1).contains(&reach);
            let samples: Vec<(f64, f64)> = rows
                .iter()
                .map(|(t, values)| (*t, values[*column]))
                .filter(|(_, v)| v.is_finite())
                .collect();
            let (start, reflected) = flume.window(distance);
            let end = reflected.min(last_time);
            let periods = ((end - start) / flume.period).floor();
            if periods < 1.0 && !compared {
                continue;
            }
            if periods < 1.0 {
                return Err(Error::SceneInvalid {
                    path: scene.source.clone(),
                    key: "time.duration".into(),
                    problem: format!(
                        "ends before gauge {name} sees one whole period of the ramped waves without a reflection: the window opens at {start:.2} s and closes at {reflected:.2} s, the samples end at {last_time:.2} s"
                    ),
                });
            }
            let window = (start, start + periods * flume.period);
            // Before the fastest linear wave, at sqrt(g h), can have reached the gauge.
            let still = still_level(&samples, distance / (flume.gravity * flume.depth).sqrt());
            let fitted = first_harmonic(&samples, window, omega);
            gauges.push(GaugeHeight {
                name: name.clone(),
                distance,
                window,
                periods: periods as u32,
                height: 2.0 * fitted,
                crest_to_trough: crest_to_trough(&samples, window),
                compared,
                series: samples.iter().map(|&(t, v)| (t, v - still)).collect(),
            });
        }
        if !gauges.iter().any(|g| g.compared) {
            return Err(Error::SceneInvalid {
                path: scene.source.clone(),
                key: "probes.probe".into(),
                problem: format!(
                    "holds no height gauge {} to {} wavelengths ({:.2} m) from the paddle",
                    GAUGE_WAVELENGTHS.0, GAUGE_WAVELENGTHS.1, wavelength
                ),
            });
        }
        Ok(Self {
            scene: scene.name.clone(),
            flume,
            particles,
            gauges,
        })
    }

    pub fn compared(&self) -> impl Iterator<Item = &GaugeHeight> {
        self.gauges.iter().filter(|g| g.compared)
    }

    /// The compared gauges' mean height, m.
    pub fn compared_height(&self) -> f64 {
        let heights: Vec<f64> = self.compared().map(|g| g.height).collect();
        heights.iter().sum::<f64>() / heights.len() as f64
    }

    /// The compared gauges' mean height over Biesel's, less 1.
    pub fn relative_error(&self) -> f64 {
        self.compared_height() / self.flume.theory_height() - 1.0
    }
}

/// Runs a flume scene (its wavemaker `flume`, `Flume::of` the scene) frame by frame under the
/// watchdog (as `wgsph run`, with no outputs) and measures its gauges, with the steps the run
/// took; `progress` shows the frames.
pub fn run_flume(
    ctx: &crate::gpu::GpuContext,
    scene: &Scene,
    flume: Flume,
    progress: &indicatif::ProgressBar,
) -> Result<(WavemakerComparison, u64)> {
    let mut stepper = crate::run::FrameStepper::new(ctx, scene)?;
    while let Some((frame, stats)) = stepper.advance(ctx, scene)? {
        progress.set_position(frame as u64 + 1);
        progress.set_message(format!(
            "t = {:.2} s, dt {:.2e} s",
            stepper.sim.simulated_time(),
            stats.dt_max
        ));
    }
    let rows: Vec<(f64, Vec<f64>)> = stepper
        .probe_log
        .map(|log| log.rows)
        .unwrap_or_default()
        .into_iter()
        .map(|r| (r.time as f64, r.values.iter().map(|&v| v as f64).collect()))
        .collect();
    let steps = stepper.sim.steps_done();
    let comparison =
        WavemakerComparison::measure(scene, flume, stepper.sim.params.particle_count, &rows)?;
    Ok((comparison, steps))
}

/// The mean elevation before the waves arrive (`until` s), the still water level.
fn still_level(samples: &[(f64, f64)], until: f64) -> f64 {
    let before: Vec<f64> = samples
        .iter()
        .filter(|(t, _)| *t <= until.max(0.0))
        .map(|s| s.1)
        .collect();
    match before.len() {
        0 => samples.first().map(|s| s.1).unwrap_or(0.0),
        n => before.iter().sum::<f64>() / n as f64,
    }
}

/// The amplitude of the least-squares fit a0 + a cos wt + b sin wt over the window.
fn first_harmonic(samples: &[(f64, f64)], window: (f64, f64), omega: f64) -> f64 {
    // Normal equations of the three basis functions.
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for &(t, v) in samples
        .iter()
        .filter(|(t, _)| *t >= window.0 && *t <= window.1)
    {
        let basis = [1.0, (omega * t).cos(), (omega * t).sin()];
        for i in 0..3 {
            r[i] += basis[i] * v;
            for j in 0..3 {
                m[i][j] += basis[i] * basis[j];
            }
        }
    }
    let solution = solve3(m, r);
    solution[1].hypot(solution[2])
}

/// Gaussian elimination with partial pivoting of a 3 x 3 system (zero where singular).
fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> [f64; 3] {
    for col in 0..3 {
        let pivot = (col..3)
            .max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))
            .unwrap_or(col);
        m.swap(col, pivot);
        r.swap(col, pivot);
        if m[col][col].abs() < 1e-300 {
            return [0.0; 3];
        }
        for row in col + 1..3 {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (cell, above) in m[row].iter_mut().zip(pivot_row).skip(col) {
                *cell -= f * above;
            }
            r[row] -= f * r[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let tail: f64 = (row + 1..3).map(|k| m[row][k] * x[k]).sum();
        x[row] = (r[row] - tail) / m[row][row];
    }
    x
}

/// The mean crest-to-trough height of the whole zero-up-crossing waves in the window, the
/// elevation taken about its mean there.
fn crest_to_trough(samples: &[(f64, f64)], window: (f64, f64)) -> f64 {
    let inside: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .filter(|(t, _)| *t >= window.0 && *t <= window.1)
        .collect();
    if inside.is_empty() {
        return f64::NAN;
    }
    let mean = inside.iter().map(|s| s.1).sum::<f64>() / inside.len() as f64;
    let ups: Vec<usize> = (1..inside.len())
        .filter(|&i| inside[i - 1].1 < mean && inside[i].1 >= mean)
        .collect();
    let heights: Vec<f64> = ups
        .windows(2)
        .map(|w| {
            let wave = &inside[w[0]..w[1]];
            let (lo, hi) = wave
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                    (lo.min(s.1), hi.max(s.1))
                });
            hi - lo
        })
        .collect();
    match heights.len() {
        0 => f64::NAN,
        n => heights.iter().sum::<f64>() / n as f64,
    }
}

/// Reads a run's probes.csv: the rows (time, values), values in the scene's probe order.
pub fn read_probe_rows(path: &Path) -> Result<Vec<(f64, Vec<f64>)>> {
    let text = std::fs::read_to_string(path).map_err(|reason| Error::SceneRead {
        path: path.to_path_buf(),
        reason,
    })?;
    let bad = |line: usize, problem: String| Error::SceneInvalid {
        path: path.to_path_buf(),
        key: format!("line {line}"),
        problem,
    };
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with('t') {
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| bad(n + 1, format!("is not a row of numbers: {e}")))?;
        let (time, rest) = values
            .split_first()
            .ok_or_else(|| bad(n + 1, "is empty".into()))?;
        rows.push((*time, rest.to_vec()));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dispersion_relation_and_biesel_match_their_limits() {
        // Shallow water: w = k sqrt(g h); deep water: w^2 = g k.
        let (g, h) = (9.81, 0.3);
        let k_shallow = wave_number(0.05, g, h);
        assert!((0.05 / k_shallow / (g * h).sqrt() - 1.0).abs() < 1e-3);
        let k_deep = wave_number(20.0, g, h);
        assert!((k_deep / (400.0 / g) - 1.0).abs() < 1e-6);
        let k = wave_number(std::f64::consts::TAU / 1.2, g, h);
        let omega = std::f64::consts::TAU / 1.2;
        assert!((omega * omega - g * k * (k * h).tanh()).abs() < 1e-10);
        // Biesel for a piston: H/S -> kh in shallow water, -> 2 in deep water.
        assert!((piston_height_ratio(1e-3) / 1e-3 - 1.0).abs() < 1e-3);
        assert!((piston_height_ratio(20.0) - 2.0).abs() < 1e-6);
    }

    #[test]
    fn the_first_harmonic_and_the_crest_to_trough_height_read_a_known_wave() {
        let omega = std::f64::consts::TAU / 0.9;
        let samples: Vec<(f64, f64)> = (0..2000)
            .map(|i| {
                let t = i as f64 * 0.01;
                let wave = 0.03 * (omega * t + 0.4).sin() + 0.004 * (2.0 * omega * t).cos();
                (t, 0.3 + wave)
            })
            .collect();
        let window = (4.0, 4.0 + 5.0 * 0.9);
        assert!((first_harmonic(&samples, window, omega) - 0.03).abs() < 1e-4);
        let h = crest_to_trough(&samples, window);
        assert!((h - 0.06).abs() < 0.01, "{h}");
    }
}
