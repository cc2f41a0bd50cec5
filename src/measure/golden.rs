//! Golden-image regression checks: render a scene's frames and compare them with stored images.
//!
//! The metric is a per-pixel threshold: a pixel differs when any channel is off by more than
//! `pixel_threshold` (of 255); a frame fails when more than `max_differing_fraction` of its
//! pixels differ. A failing frame gets `frame_NNNNN.actual.png` (what was rendered) and
//! `frame_NNNNN.diff.png` (differing pixels in red over a dimmed copy of the golden) beside its
//! golden image.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::export::png::write_png;
use crate::gpu::GpuContext;
use crate::render::Renderer;
use crate::run::{frame_file, frame_progress, FrameStepper};
use crate::scene::Scene;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest per-channel difference (0-255) that still counts as the same pixel.
    pub pixel_threshold: u8,
    /// Largest fraction of differing pixels a frame may have and pass.
    pub max_differing_fraction: f64,
}

impl Default for Tolerance {
    /// Loose enough for float differences between CPUs running lavapipe (a particle edge moving
    /// by a pixel here and there); tight enough to catch a changed colour map, camera or physics
    /// parameter (see tests/golden.rs, which checks each).
    fn default() -> Self {
        Self {
            pixel_threshold: 24,
            max_differing_fraction: 0.005,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FrameReport {
    pub frame: u32,
    pub golden: PathBuf,
    /// Fraction of pixels that differ (1.0 when the golden is missing or of another size).
    pub differing_fraction: f64,
    pub max_channel_difference: u8,
    pub passed: bool,
    /// Why a frame could not be compared, if it could not.
    pub problem: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    pub scene: String,
    pub tolerance: Tolerance,
    pub blessed: bool,
    pub frames: Vec<FrameReport>,
}

impl CheckReport {
    pub fn passed(&self) -> bool {
        self.frames.iter().all(|f| f.passed)
    }

    pub fn failures(&self) -> usize {
        self.frames.iter().filter(|f| !f.passed).count()
    }
}

impl std::fmt::Display for CheckReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let t = &self.tolerance;
        if self.blessed {
            writeln!(
                f,
                "blessed {} golden frames of {}",
                self.frames.len(),
                self.scene
            )?;
            for frame in &self.frames {
                writeln!(f, "  wrote {}", frame.golden.display())?;
            }
            return Ok(());
        }
        writeln!(
            f,
            "{}: threshold {:.2}% of pixels differing by more than {}/255",
            self.scene,
            100.0 * t.max_differing_fraction,
            t.pixel_threshold
        )?;
        for frame in &self.frames {
            let verdict = if frame.passed { "ok  " } else { "FAIL" };
            match &frame.problem {
                Some(problem) => writeln!(f, "  {verdict} {}: {problem}", frame.golden.display())?,
                None => writeln!(
                    f,
                    "  {verdict} {}: {:.3}% of pixels differ (threshold {:.2}%), largest channel difference {}",
                    frame.golden.display(),
                    100.0 * frame.differing_fraction,
                    100.0 * t.max_differing_fraction,
                    frame.max_channel_difference
                )?,
            }
        }
        write!(
            f,
            "{} of {} frames match",
            self.frames.len() - self.failures(),
            self.frames.len()
        )
    }
}

/// Per-pixel comparison of two tight RGBA8 images of one size.
pub fn compare(actual: &[u8], golden: &[u8], pixel_threshold: u8) -> (f64, u8, Vec<bool>) {
    let mut max = 0u8;
    let differs: Vec<bool> = actual
        .chunks_exact(4)
        .zip(golden.chunks_exact(4))
        .map(|(a, g)| {
            let d = (0..3).map(|c| a[c].abs_diff(g[c])).max().unwrap_or(0);
            max = max.max(d);
            d > pixel_threshold
        })
        .collect();
    let fraction = differs.iter().filter(|&&d| d).count() as f64 / differs.len().max(1) as f64;
    (fraction, max, differs)
}

/// Differing pixels in red over a dimmed grey copy of the golden image.
pub fn difference_image(golden: &[u8], differs: &[bool]) -> Vec<u8> {
    golden
        .chunks_exact(4)
        .zip(differs)
        .flat_map(|(g, &d)| {
            if d {
                [255, 0, 0, 255]
            } else {
                let grey = ((g[0] as u32 + g[1] as u32 + g[2] as u32) / 9) as u8;
                [grey, grey, grey, 255]
            }
        })
        .collect()
}

fn load_rgba(path: &Path) -> std::result::Result<(u32, u32, Vec<u8>), String> {
    let image = image::open(path).map_err(|e| e.to_string())?.to_rgba8();
    Ok((image.width(), image.height(), image.into_raw()))
}

fn sibling(golden: &Path, suffix: &str) -> PathBuf {
    let stem = golden.file_stem().unwrap_or_default().to_string_lossy();
    golden.with_file_name(format!("{stem}.{suffix}.png"))
}

/// Renders every frame of `scene` and compares it with `dir/frame_NNNNN.png`, or (with `bless`)
/// writes the goldens.
pub fn check_scene(
    ctx: &GpuContext,
    scene: &Scene,
    dir: &Path,
    tolerance: Tolerance,
    bless: bool,
    show_progress: bool,
) -> Result<CheckReport> {
    if bless {
        std::fs::create_dir_all(dir).map_err(|reason| Error::OutputDir {
            path: dir.to_path_buf(),
            reason,
        })?;
    } else if !dir.is_dir() {
        return Err(Error::OutputDir {
            path: dir.to_path_buf(),
            reason: std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "no golden folder here; make one with --bless",
            ),
        });
    }
    let renderer = Renderer::new(ctx, scene);
    let mut stepper = FrameStepper::new(ctx, scene)?;
    let progress = frame_progress(show_progress, scene.frame_count());
    let (w, h) = (renderer.width, renderer.height);
    let mut frames = Vec::new();
    while let Some((frame, _)) = stepper.advance(ctx, scene)? {
        let actual = renderer.render_at(
            ctx,
            stepper.sim.particle_buffer(),
            stepper.sim.particle_count(),
            frame as f32 / scene.frame_rate,
        )?;
        let golden = dir.join(frame_file(frame, "png"));
        let (actual_path, diff_path) = (sibling(&golden, "actual"), sibling(&golden, "diff"));
        let mut report = FrameReport {
            frame,
            golden: golden.clone(),
            differing_fraction: 0.0,
            max_channel_difference: 0,
            passed: true,
            problem: None,
        };
        if bless {
            write_png(&golden, &actual, w, h)?;
        } else {
            match load_rgba(&golden) {
                Err(e) => {
                    report.problem = Some(format!(
                        "cannot read the golden image ({e}); make it with --bless"
                    ));
                }
                Ok((gw, gh, _)) if (gw, gh) != (w, h) => {
                    report.problem = Some(format!("golden is {gw}x{gh}, rendered {w}x{h}"));
                }
                Ok((_, _, golden_rgba)) => {
                    let (fraction, max, differs) =
                        compare(&actual, &golden_rgba, tolerance.pixel_threshold);
                    report.differing_fraction = fraction;
                    report.max_channel_difference = max;
                    report.passed = fraction <= tolerance.max_differing_fraction;
                    if !report.passed {
                        write_png(&diff_path, &difference_image(&golden_rgba, &differs), w, h)?;
                    }
                }
            }
            if report.problem.is_some() {
                report.passed = false;
                report.differing_fraction = 1.0;
            }
        }
        if report.passed {
            // Results of an earlier failure would be stale now.
            let _ = std::fs::remove_file(&actual_path);
            let _ = std::fs::remove_file(&diff_path);
        } else {
            write_png(&actual_path, &actual, w, h)?;
        }
        frames.push(report);
        progress.inc(1);
    }
    progress.finish_and_clear();
    Ok(CheckReport {
        scene: scene.name.clone(),
        tolerance,
        blessed: bless,
        frames,
    })
}
