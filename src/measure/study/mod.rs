//! `wgsph study`: what accuracy costs in time. A study definition (TOML, `scenes/studies/`) names
//! cases, each a base scene, an error measure and the settings to sweep; every variant is run and
//! timed in this process, and the results go out as a CSV, a markdown table and one plot of
//! error against wall time per case and error measure, with the Pareto front marked.
//!
//! Settings are swept one at a time around the base scene (each listed value replaces the base's
//! own, the others stay), so each point answers "what does changing this one thing buy".

pub mod measures;
pub mod plot;
mod settings;
pub mod shard;
mod tables;

pub use settings::{Setting, Sweep};
pub use tables::{
    convergence_markdown, csv, front_self_convergence_markdown, markdown, observed_order,
    pareto_front, spacing_runs,
};

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::gpu::GpuContext;
use crate::scene::Scene;
use measures::Measure;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    name: String,
    #[serde(rename = "case")]
    cases: Vec<RawCase>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: String,
    /// Relative to the study file.
    scene: PathBuf,
    measure: Measure,
    /// Measured data (T,Z CSV) for `dam_break_front`, relative to the study file.
    data: Option<PathBuf>,
    /// Simulated seconds, overriding the scene's duration.
    duration: Option<f32>,
    /// The same for `--quick`.
    quick_duration: Option<f32>,
    /// Steps of the `reference_divergence` measure.
    steps: Option<u32>,
    #[serde(default)]
    sweep: Sweep,
    /// The sweep for `--quick` (default: no sweep, the base only).
    #[serde(default)]
    quick: Sweep,
}

/// A validated case.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    pub scene: Scene,
    pub measure: Measure,
    /// The measurements a dam-break case is compared with (T, Z), read on load.
    pub data: Option<Vec<(f64, f64)>>,
    pub steps: u32,
    pub settings: Vec<Setting>,
}

#[derive(Debug, Clone)]
pub struct Study {
    pub name: String,
    pub source: PathBuf,
    pub cases: Vec<Case>,
}

impl Study {
    pub fn load(path: &Path, quick: bool) -> Result<Self> {
        Self::load_from(crate::bundled::Source::Files, path, quick)
    }

    /// The bundled default study, with the scenes and data it names.
    pub fn default_study(quick: bool) -> Result<Self> {
        let path = Path::new(crate::bundled::DEFAULT_STUDY);
        Self::load_from(crate::bundled::Source::Bundled, path, quick)
    }

    /// Loads a study and everything it names from the file system or the bundled copies.
    pub fn load_from(source: crate::bundled::Source, path: &Path, quick: bool) -> Result<Self> {
        let text = source.read(path)?;
        let raw: RawStudy = toml::from_str(&text).map_err(|e| Error::SceneParse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let invalid = |key: String, problem: String| Error::SceneInvalid {
            path: path.to_path_buf(),
            key,
            problem,
        };
        if raw.cases.is_empty() {
            return Err(invalid("case".into(), "needs at least one [[case]]".into()));
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut cases = Vec::new();
        for (i, raw_case) in raw.cases.into_iter().enumerate() {
            let key = |field: &str| format!("case[{i}].{field}");
            let mut scene = Scene::load_from(source, &dir.join(&raw_case.scene))?;
            let duration = if quick {
                raw_case.quick_duration.or(raw_case.duration)
            } else {
                raw_case.duration
            };
            if let Some(d) = duration {
                if !(d.is_finite() && d > 0.0) {
                    return Err(invalid(
                        key("duration"),
                        format!("must be positive, got {d}"),
                    ));
                }
                scene.duration = d;
            }
            let data = raw_case
                .data
                .map(|d| crate::measure::validation::load_front_data_from(source, &dir.join(d)))
                .transpose()?;
            if raw_case.measure == Measure::DamBreakFront && data.is_none() {
                return Err(invalid(
                    key("data"),
                    "is needed by measure \"dam_break_front\": a T,Z CSV of measured fronts".into(),
                ));
            }
            let sweep = if quick {
                &raw_case.quick
            } else {
                &raw_case.sweep
            };
            let settings = sweep.settings();
            for setting in &settings {
                if let Some(bad) = match setting {
                    Setting::Spacing(v)
                    | Setting::Dt(v)
                    | Setting::Cfl(v)
                    | Setting::SpeedOfSound(v) => (!(v.is_finite() && *v > 0.0)).then_some(*v),
                    Setting::Dfsph { tolerance, dt } => [*tolerance, *dt]
                        .into_iter()
                        .find(|v| !(v.is_finite() && *v > 0.0)),
                    _ => None,
                } {
                    return Err(invalid(
                        key("sweep"),
                        format!("{} must be positive, got {bad}", setting.label()),
                    ));
                }
                setting
                    .apply(&scene)
                    .map_err(|problem| invalid(key("sweep"), problem))?;
            }
            cases.push(Case {
                name: raw_case.name,
                scene,
                measure: raw_case.measure,
                data,
                steps: raw_case.steps.unwrap_or(100),
                settings,
            });
        }
        Ok(Self {
            name: raw.name,
            source: path.to_path_buf(),
            cases,
        })
    }

    pub fn run_count(&self) -> usize {
        self.cases.iter().map(|c| c.settings.len()).sum()
    }

    /// Every run in order, each with its stable index (from 1) and key.
    pub fn runs(&self) -> Vec<shard::Run<'_>> {
        let mut out = Vec::new();
        for case in &self.cases {
            for setting in &case.settings {
                out.push(shard::Run {
                    index: out.len() + 1,
                    key: shard::run_key(&case.name, setting),
                    case,
                    setting,
                });
            }
        }
        out
    }
}

/// One run of a study: its settings, the wall time it took and its errors (or why it failed).
#[derive(Debug, Clone)]
pub struct Point {
    pub case: String,
    pub measure: Measure,
    pub setting: Setting,
    pub particles: u32,
    /// The run's particle spacing, m.
    pub spacing: f32,
    pub steps: u64,
    pub wall_seconds: f64,
    /// (error name, value); NaN when the run went unstable or the measure is undefined for it.
    pub errors: Vec<(&'static str, f64)>,
    /// Why the run failed (the watchdog's message), if it did.
    pub unstable: Option<String>,
    /// Extra numbers of the measure, e.g. the f64 reference's wall time.
    pub notes: Vec<(String, f64)>,
}

impl Point {
    /// Its errors in brief, or "unstable".
    pub fn summary(&self) -> String {
        match &self.unstable {
            Some(_) => "unstable".to_string(),
            None => self
                .errors
                .iter()
                .map(|(n, v)| format!("{n} {v:.4e}"))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }
}

/// Runs every case and setting; `progress` is told after each run.
pub fn run_study(
    ctx: &GpuContext,
    study: &Study,
    mut progress: impl FnMut(&Point),
) -> Result<Vec<Point>> {
    let mut points = Vec::new();
    for run in study.runs() {
        let point = run_one(ctx, run.case, run.setting)?;
        progress(&point);
        points.push(point);
    }
    Ok(points)
}

/// One run of a case with one setting: its measure, timed; an unstable run is a point with
/// NaN errors and the watchdog's message.
pub fn run_one(ctx: &GpuContext, case: &Case, setting: &Setting) -> Result<Point> {
    let scene = setting
        .apply(&case.scene)
        .expect("settings were checked on load");
    let start = Instant::now();
    let outcome = measures::measure(ctx, case, &scene);
    let wall_seconds = start.elapsed().as_secs_f64();
    Ok(match outcome {
        Ok(m) => Point {
            case: case.name.clone(),
            measure: case.measure,
            setting: setting.clone(),
            particles: m.particles,
            spacing: scene.spacing,
            steps: m.steps,
            wall_seconds: m.timed_seconds.unwrap_or(wall_seconds),
            unstable: None,
            errors: m.errors,
            notes: m.notes,
        },
        Err(e @ Error::Unstable { .. }) => Point {
            case: case.name.clone(),
            measure: case.measure,
            setting: setting.clone(),
            particles: 0,
            spacing: scene.spacing,
            steps: 0,
            wall_seconds,
            errors: case
                .measure
                .error_names()
                .iter()
                .map(|&n| (n, f64::NAN))
                .collect(),
            unstable: Some(e.to_string()),
            notes: vec![],
        },
        Err(e) => return Err(e),
    })
}

/// Writes `<name>.csv`, `<name>.md` and one PNG per case and error measure into `out`; returns
/// the files written.
pub fn write_outputs(
    out: &Path,
    study: &Study,
    adapter: &str,
    points: &[Point],
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).map_err(|reason| Error::OutputDir {
        path: out.to_path_buf(),
        reason,
    })?;
    let mut files = Vec::new();
    let csv_path = out.join(format!("{}.csv", study.name));
    files.push(crate::export::write_text(&csv_path, &csv(points))?);
    let md_path = out.join(format!("{}.md", study.name));
    files.push(crate::export::write_text(
        &md_path,
        &markdown(adapter, points),
    )?);
    let convergence = convergence_markdown(study, points);
    if !convergence.is_empty() {
        let path = out.join(format!("{}_convergence.md", study.name));
        files.push(crate::export::write_text(
            &path,
            &format!("Adapter: {adapter}\n{convergence}"),
        )?);
    }
    for case in &study.cases {
        for (index, error) in case.measure.error_names().iter().enumerate() {
            let path = out.join(format!("{}_{}.png", case.name, error));
            let title = format!("{}: {} against wall time ({adapter})", case.name, error);
            files.push(plot::write_plot(&path, &title, points, &case.name, index)?);
            let runs = spacing_runs(points, &case.name);
            if !runs.is_empty() {
                let path = out.join(format!("{}_{}_convergence.png", case.name, error));
                let order = observed_order(&runs, index)
                    .map(|o| format!("observed order {o:.2}"))
                    .unwrap_or_else(|| "no order".into());
                let title = format!("{}: {} against spacing, {order}", case.name, error);
                files.push(plot::write_convergence_plot(&path, &title, &runs, index)?);
            }
        }
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    /// The bundled default study resolves every scene and data file it names without the
    /// repository's files, quick or not.
    #[test]
    fn the_bundled_default_study_loads_from_anywhere() {
        for quick in [true, false] {
            let study = super::Study::default_study(quick).unwrap();
            assert!(study.run_count() > 0);
            assert!(study.cases.iter().any(|c| c.data.is_some()));
        }
    }

    fn front_run(spacing: f32, fronts: &[(f64, f64)]) -> super::Point {
        super::Point {
            case: "dam".into(),
            measure: super::Measure::DamBreakFront,
            setting: super::Setting::Spacing(spacing),
            particles: 1,
            spacing,
            steps: 1,
            wall_seconds: 1.0,
            errors: vec![],
            unstable: None,
            notes: fronts
                .iter()
                .map(|&(t, z)| (super::measures::front_note(t), z))
                .chain([("final_front".to_string(), 9.0)])
                .collect(),
        }
    }

    /// Fronts 8% and 2% off the finest at the same times: the differences are 8% and 2%
    /// relative to the finer run, and halving the spacing quarters it (order 2).
    #[test]
    fn the_front_self_convergence_compares_each_run_with_the_next_finer() {
        let times = [0.5, 1.0, 2.0];
        let scaled =
            |k: f64| -> Vec<(f64, f64)> { times.iter().map(|&t| (t, k * (1.0 + t))).collect() };
        let coarse = front_run(0.04, &scaled(1.08 * 1.02));
        let middle = front_run(0.02, &scaled(1.02));
        let fine = front_run(0.01, &scaled(1.0));
        let d = super::measures::front_difference(&coarse, &middle).unwrap();
        assert!((d - 0.08).abs() < 1e-12, "{d}");
        let table = super::front_self_convergence_markdown("dam", &[&coarse, &middle, &fine]);
        assert!(table.contains("| 0.04 | 0.02 | 8.0000e-2 |  |"), "{table}");
        assert!(
            table.contains("| 0.02 | 0.01 | 2.0000e-2 | 2.00 |"),
            "{table}"
        );
        // A run without front notes shares no times with the others.
        let mut bare = front_run(0.005, &[]);
        bare.notes.clear();
        assert_eq!(super::measures::front_difference(&fine, &bare), None);
    }

    /// A lift speed sweeps every lifted obstacle's speed, and is refused for a scene that
    /// lifts none, or for a speed that would not lift.
    #[test]
    fn a_lift_speed_applies_to_the_lifted_obstacles_only() {
        let gate = crate::Scene::load(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenes/studies/martin_moyce_gate.toml"
        )))
        .unwrap();
        assert!(gate.has_lifted_obstacles());
        let faster = super::Setting::LiftSpeed(4.0).apply(&gate).unwrap();
        assert_eq!(faster.obstacle_lift_speeds, vec![4.0]);
        assert!(super::Setting::LiftSpeed(0.0).apply(&gate).is_err());
        let still = crate::Scene::default_scene();
        let refused = super::Setting::LiftSpeed(4.0).apply(&still).unwrap_err();
        assert!(refused.contains("lifts no obstacle"), "{refused}");
    }
}
