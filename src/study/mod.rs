//! `wgsph study`: what accuracy costs in time. A study definition (TOML, `scenes/studies/`) names
//! cases, each a base scene, an error measure and the settings to sweep; every variant is run and
//! timed in this process, and the results go out as a CSV, a markdown table and one plot of
//! error against wall time per case and error measure, with the Pareto front marked.
//!
//! Settings are swept one at a time around the base scene (each listed value replaces the base's
//! own, the others stay), so each point answers "what does changing this one thing buy".

pub mod measures;
pub mod plot;
pub mod shard;

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::gpu::GpuContext;
use crate::scene::{
    AdaptiveTimeStep, BoundaryMethod, BoundarySampling, DfsphParams, DummyBoundary,
    EquationOfStateParams, ImpulseBoundary, ParticleBoundary, PressureForce, PressureModel,
    SamplePressure, Scene, Viscosity, WallPressure,
};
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

/// The settings a case may sweep; each value is one run.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Particle spacing, m (the kernel radius keeps its ratio to it).
    #[serde(default)]
    pub spacing: Vec<f32>,
    /// Fixed time step, s (the largest step when the scene's step adapts).
    #[serde(default)]
    pub dt: Vec<f32>,
    /// CFL factor of the adaptive step (turns it on for a fixed-step scene).
    #[serde(default)]
    pub cfl: Vec<f32>,
    /// Speed of sound, m/s (Tait's c; for Yan and the ideal gas, the stiffness giving it).
    #[serde(default)]
    pub speed_of_sound: Vec<f32>,
    /// "impulse", "particles" or "dummy_particles".
    #[serde(default)]
    pub boundary: Vec<String>,
    /// "harada" or "monaghan".
    #[serde(default)]
    pub pressure_force: Vec<String>,
    /// Dummy-particle walls' pressure: "conservative" or "extrapolated" (the scene's walls
    /// become dummy particles if they are not).
    #[serde(default)]
    pub wall_pressure: Vec<String>,
    /// The smoothing kernels: "muller" or "wendland".
    #[serde(default)]
    pub kernel: Vec<String>,
    /// The force gradient's normalisation: "kernel" or "lattice".
    #[serde(default)]
    pub gradient: Vec<String>,
    /// The DFSPH solver instead of the scene's equation of state, as [density tolerance,
    /// largest step in s] pairs: the walls (boundary particles) are sampled on the fluid
    /// lattice, artificial viscosity keeps the speed of sound it had.
    #[serde(default)]
    pub dfsph: Vec<[f32; 2]>,
    /// The lift speed, m/s, of every obstacle the base scene lifts (a dam-break gate).
    #[serde(default)]
    pub lift_speed: Vec<f32>,
}

/// One setting changed from the base scene.
#[derive(Debug, Clone, PartialEq)]
pub enum Setting {
    Base,
    Spacing(f32),
    Dt(f32),
    Cfl(f32),
    SpeedOfSound(f32),
    Boundary(String),
    PressureForce(String),
    WallPressure(String),
    Kernel(String),
    Gradient(String),
    Dfsph { tolerance: f32, dt: f32 },
    LiftSpeed(f32),
}

impl Setting {
    /// The label on the plot and in the table.
    pub fn label(&self) -> String {
        match self {
            Setting::Base => "base".into(),
            Setting::Spacing(v) => format!("spacing {v}"),
            Setting::Dt(v) => format!("dt {v}"),
            Setting::Cfl(v) => format!("cfl {v}"),
            Setting::SpeedOfSound(v) => format!("c {v}"),
            Setting::Boundary(v) => format!("boundary {v}"),
            Setting::PressureForce(v) => format!("force {v}"),
            Setting::WallPressure(v) => format!("walls {v}"),
            Setting::Kernel(v) => format!("kernel {v}"),
            Setting::Gradient(v) => format!("gradient {v}"),
            Setting::Dfsph { tolerance, dt } => format!("dfsph tol {tolerance} dt {dt}"),
            Setting::LiftSpeed(v) => format!("lift {v} m/s"),
        }
    }

    /// The base scene with this setting; the problem (for the study's error) if it cannot be.
    pub fn apply(&self, base: &Scene) -> std::result::Result<Scene, String> {
        let mut scene = base.clone();
        let rho0 = scene.material.rest_density;
        match self {
            Setting::Base => {}
            Setting::Spacing(s) => apply_spacing(&mut scene, *s),
            Setting::Dt(dt) => scene.dt = *dt,
            Setting::Cfl(cfl) => {
                let adaptive = scene.adaptive.unwrap_or(AdaptiveTimeStep {
                    cfl: 0.4,
                    force_factor: 0.25,
                    viscous_factor: 0.125,
                    min_dt: 1e-6,
                });
                scene.adaptive = Some(AdaptiveTimeStep {
                    cfl: *cfl,
                    ..adaptive
                });
            }
            Setting::SpeedOfSound(c) => match &mut scene.effects.pressure {
                PressureModel::Tait(t) => t.speed_of_sound = *c,
                PressureModel::Yan(EquationOfStateParams { stiffness, .. }) => {
                    *stiffness = c * c * rho0 / 3.0
                }
                PressureModel::IdealGas(EquationOfStateParams { stiffness, .. }) => {
                    *stiffness = c * c
                }
                PressureModel::Dfsph(_) => {
                    return Err("speed_of_sound: DFSPH has no equation of state".into())
                }
            },
            Setting::Boundary(method) => apply_boundary(&mut scene, method)?,
            Setting::PressureForce(form) => {
                let force = match form.as_str() {
                    "harada" => PressureForce::Harada,
                    "monaghan" => PressureForce::Monaghan,
                    other => {
                        return Err(format!(
                            "pressure_force {other:?} is not one of \"harada\", \"monaghan\""
                        ))
                    }
                };
                match &mut scene.effects.pressure {
                    PressureModel::Tait(t) => t.force = Some(force),
                    PressureModel::Yan(p) | PressureModel::IdealGas(p) => p.force = Some(force),
                    PressureModel::Dfsph(_) => {
                        return Err("pressure_force: DFSPH's is the symmetric form only".into())
                    }
                }
            }
            Setting::Gradient(name) => {
                scene.gradient = match name.as_str() {
                    "kernel" => crate::scene::GradientNormalisation::Kernel,
                    "lattice" => crate::scene::GradientNormalisation::Lattice,
                    other => {
                        return Err(format!(
                            "gradient {other:?} is not one of \"kernel\", \"lattice\""
                        ))
                    }
                };
            }
            Setting::Kernel(name) => {
                scene.kernel = match name.as_str() {
                    "muller" => crate::scene::SmoothingKernel::Muller,
                    "wendland" => crate::scene::SmoothingKernel::Wendland,
                    other => {
                        return Err(format!(
                            "kernel {other:?} is not one of \"muller\", \"wendland\""
                        ))
                    }
                };
                if scene.effects.pressure.dfsph().is_some()
                    && scene.kernel != crate::scene::SmoothingKernel::Muller
                {
                    return Err("kernel: DFSPH runs with the paper's kernels".into());
                }
            }
            Setting::WallPressure(name) => {
                let pressure = match name.as_str() {
                    "conservative" => WallPressure::Conservative,
                    "extrapolated" => WallPressure::Extrapolated,
                    other => {
                        return Err(format!(
                        "wall_pressure {other:?} is not one of \"conservative\", \"extrapolated\""
                    ))
                    }
                };
                let walls = match scene.effects.boundary {
                    BoundaryMethod::DummyParticles(d) => d,
                    _ => Default::default(),
                };
                if scene.effects.pressure.dfsph().is_some() {
                    return Err("wall_pressure: DFSPH runs on lattice boundary particles".into());
                }
                scene.effects.boundary =
                    BoundaryMethod::DummyParticles(DummyBoundary { pressure, ..walls });
            }
            Setting::Dfsph { tolerance, dt } => {
                if scene.has_lifted_obstacles() {
                    return Err("dfsph: DFSPH does not lift obstacles".into());
                }
                apply_dfsph(&mut scene, *tolerance, *dt)
            }
            Setting::LiftSpeed(v) => {
                if !scene.has_lifted_obstacles() {
                    return Err("lift_speed: the base scene lifts no obstacle".into());
                }
                if !(v.is_finite() && *v > 0.0) {
                    return Err(format!("lift_speed: must be positive, got {v}"));
                }
                for speed in scene.obstacle_lift_speeds.iter_mut().filter(|s| **s > 0.0) {
                    *speed = *v;
                }
            }
        }
        Ok(scene)
    }
}

/// A new spacing with the kernel radius's ratio to it kept.
fn apply_spacing(scene: &mut Scene, s: f32) {
    let ratio = scene.kernel_radius / scene.spacing;
    scene.spacing = s;
    scene.kernel_radius = ratio * s;
    // A periodic axis (a plane flow's width) becomes the least whole number of
    // spacings that holds three kernel radii, if it is now too narrow or not a
    // whole number of spacings; fluid blocks that spanned it span it still.
    for axis in (0..3).filter(|&a| scene.periodic[a]) {
        let (min, max) = (scene.domain.min[axis], scene.domain.max[axis]);
        let layers = (max - min) / s;
        let whole = (layers - layers.round()).abs() <= 1e-3;
        let least = (3.0 * scene.kernel_radius / s - 1e-3).ceil();
        if whole && layers.round() >= least {
            continue;
        }
        let width = least.max(layers.round()) * s;
        for fluid in &mut scene.fluids {
            if (fluid.region.min[axis] - min).abs() < 1e-6
                && (fluid.region.max[axis] - max).abs() < 1e-6
            {
                fluid.region.max[axis] = min + width;
            }
        }
        scene.domain.max[axis] = min + width;
    }
}

fn apply_boundary(scene: &mut Scene, method: &str) -> std::result::Result<(), String> {
    scene.effects.boundary = match method {
        "impulse" => BoundaryMethod::Impulse(ImpulseBoundary {
            restitution: 0.3,
            wall_density_scale: None,
        }),
        "particles" => BoundaryMethod::Particles(ParticleBoundary {
            friction: 0.0,
            volume_scale: None,
            sampling: Default::default(),
            pressure: Default::default(),
        }),
        "dummy_particles" => BoundaryMethod::DummyParticles(Default::default()),
        other => {
            return Err(format!(
                "boundary {other:?} is not one of \"impulse\", \"particles\", \"dummy_particles\""
            ))
        }
    };
    if !scene.obstacles.is_empty() && method == "impulse" {
        return Err("obstacles need boundary particles".into());
    }
    Ok(())
}

/// DFSPH at `tolerance` with a largest step `dt`, on lattice boundary particles and the paper's
/// kernels.
fn apply_dfsph(scene: &mut Scene, tolerance: f32, dt: f32) {
    let rho0 = scene.material.rest_density;
    let c = scene.effects.pressure.speed_of_sound(rho0);
    if let Some(Viscosity::Artificial(a)) = &mut scene.effects.viscosity {
        a.speed_of_sound = a.speed_of_sound.or((c > 0.0).then_some(c));
    }
    scene.effects.pressure = PressureModel::Dfsph(DfsphParams {
        density_tolerance: tolerance,
        ..Default::default()
    });
    // DFSPH solves against lattice samples holding a pressure of their own, as the shipped DFSPH
    // scenes do, with the base scene's kernel and gradient normalisation (a uniform scale on the
    // force gradient leaves the solves' velocity correction as it is and scales the pressure
    // that makes it).
    match &mut scene.effects.boundary {
        BoundaryMethod::Particles(p) => {
            p.sampling = BoundarySampling::Lattice;
            p.pressure = SamplePressure::Solved;
        }
        BoundaryMethod::DummyParticles(_) => {
            scene.effects.boundary = BoundaryMethod::Particles(ParticleBoundary {
                friction: 0.0,
                volume_scale: None,
                sampling: BoundarySampling::Lattice,
                pressure: SamplePressure::Solved,
            })
        }
        BoundaryMethod::Impulse(_) => {}
    }
    scene.dt = dt;
}

impl Sweep {
    /// The base, then every value of every setting.
    pub fn settings(&self) -> Vec<Setting> {
        let mut out = vec![Setting::Base];
        out.extend(self.spacing.iter().map(|&v| Setting::Spacing(v)));
        out.extend(self.dt.iter().map(|&v| Setting::Dt(v)));
        out.extend(self.cfl.iter().map(|&v| Setting::Cfl(v)));
        out.extend(
            self.speed_of_sound
                .iter()
                .map(|&v| Setting::SpeedOfSound(v)),
        );
        out.extend(self.boundary.iter().cloned().map(Setting::Boundary));
        out.extend(
            self.pressure_force
                .iter()
                .cloned()
                .map(Setting::PressureForce),
        );
        out.extend(
            self.wall_pressure
                .iter()
                .cloned()
                .map(Setting::WallPressure),
        );
        out.extend(self.kernel.iter().cloned().map(Setting::Kernel));
        out.extend(self.gradient.iter().cloned().map(Setting::Gradient));
        out.extend(
            self.dfsph
                .iter()
                .map(|&[tolerance, dt]| Setting::Dfsph { tolerance, dt }),
        );
        out.extend(self.lift_speed.iter().map(|&v| Setting::LiftSpeed(v)));
        out
    }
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
                .map(|d| crate::validation::load_front_data_from(source, &dir.join(d)))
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

/// `case,measure,setting,particles,steps,wall_s,<two errors>,notes,unstable`, one row per run;
/// notes are `name=value` pairs joined by `;`.
pub fn csv(points: &[Point]) -> String {
    let mut out = String::from(
        "case,measure,setting,particles,steps,wall_s,error_name,error,error2_name,error2,notes,unstable\n",
    );
    for p in points {
        let error = |i: usize| {
            p.errors
                .get(i)
                .map(|(n, v)| format!("{n},{v:.6e}"))
                .unwrap_or_else(|| ",".into())
        };
        let note = p
            .notes
            .iter()
            .map(|(n, v)| format!("{n}={v:.6e}"))
            .collect::<Vec<_>>()
            .join(";");
        out.push_str(&format!(
            "{},{},{},{},{},{:.4},{},{},{},{}\n",
            p.case,
            p.measure.name(),
            p.setting.label(),
            p.particles,
            p.steps,
            p.wall_seconds,
            error(0),
            error(1),
            note,
            p.unstable.is_some()
        ));
    }
    out
}

/// A markdown table of every run, and which runs lie on each case's Pareto front.
pub fn markdown(adapter: &str, points: &[Point]) -> String {
    let mut out = format!("Adapter: {adapter}\n\n");
    out.push_str("| case | setting | particles | steps | wall time (s) | error | value | on the front |\n|---|---|---:|---:|---:|---|---:|---|\n");
    for p in points {
        for (k, (name, value)) in p.errors.iter().enumerate() {
            let on_front = pareto_front(points, &p.case, k)
                .iter()
                .any(|q| std::ptr::eq(*q, p));
            out.push_str(&format!(
                "| {} | {} | {} | {} | {:.2} | {} | {} | {} |\n",
                p.case,
                p.setting.label(),
                p.particles,
                p.steps,
                p.wall_seconds,
                name,
                match (&p.unstable, value.is_finite()) {
                    (Some(_), _) => "unstable".to_string(),
                    // e.g. a tank too small at this spacing to have an interior to fit.
                    (None, false) => "n/a".to_string(),
                    (None, true) => format!("{value:.4e}"),
                },
                if on_front { "yes" } else { "" }
            ));
        }
    }
    out
}

/// The runs of `case` that differ from its base in the spacing only (the base included), for
/// the convergence plot, coarsest first; empty when the case sweeps no spacing.
pub fn spacing_runs<'a>(points: &'a [Point], case: &str) -> Vec<&'a Point> {
    let mut runs: Vec<&Point> = points
        .iter()
        .filter(|p| p.case == case)
        .filter(|p| matches!(p.setting, Setting::Base | Setting::Spacing(_)))
        .collect();
    if !runs
        .iter()
        .any(|p| matches!(p.setting, Setting::Spacing(_)))
    {
        return vec![];
    }
    runs.sort_by(|a, b| b.spacing.total_cmp(&a.spacing));
    runs
}

/// The observed order of convergence of error `index` over `runs`: the least-squares slope of
/// log(error) against log(spacing) over the stable runs with a positive error (None with fewer
/// than two). Positive when the error falls as the spacing does.
pub fn observed_order(runs: &[&Point], index: usize) -> Option<f64> {
    let points: Vec<(f64, f64)> = runs
        .iter()
        .filter(|p| p.unstable.is_none())
        .filter_map(|p| {
            let e = p.errors.get(index)?.1;
            (e.is_finite() && e > 0.0).then(|| ((p.spacing as f64).ln(), e.ln()))
        })
        .collect();
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (x, y) in &points {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
    }
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The convergence table: for every case that sweeps the spacing, each error's value at every
/// spacing and its observed order.
pub fn convergence_markdown(study: &Study, points: &[Point]) -> String {
    let mut out = String::new();
    for case in &study.cases {
        let runs = spacing_runs(points, &case.name);
        if runs.is_empty() {
            continue;
        }
        for (index, name) in case.measure.error_names().iter().enumerate() {
            out.push_str(&format!(
                "\n{} / {name}: observed order of convergence {}\n\n| spacing (m) | particles | wall time (s) | {name} |\n|---:|---:|---:|---:|\n",
                case.name,
                observed_order(&runs, index)
                    .map(|o| format!("{o:.2}"))
                    .unwrap_or_else(|| "n/a".into())
            ));
            for p in &runs {
                let value = p.errors.get(index).map(|(_, e)| *e).unwrap_or(f64::NAN);
                out.push_str(&format!(
                    "| {} | {} | {:.2} | {} |\n",
                    p.spacing,
                    p.particles,
                    p.wall_seconds,
                    if p.unstable.is_some() {
                        "unstable".to_string()
                    } else {
                        format!("{value:.4e}")
                    }
                ));
            }
        }
        if case.measure == Measure::DamBreakFront {
            out.push_str(&front_self_convergence_markdown(&case.name, &runs));
        }
    }
    out
}

/// The dam-break runs' self-convergence: for each run, the RMS relative difference of its front
/// from the next finer run's at the measured times, and the observed order between successive
/// differences (how fast the solution settles as the spacing falls, whatever the measurements
/// say). Empty when fewer than two stable runs.
pub fn front_self_convergence_markdown(case: &str, runs: &[&Point]) -> String {
    let stable: Vec<&Point> = runs
        .iter()
        .copied()
        .filter(|p| p.unstable.is_none())
        .collect();
    let differences: Vec<(f32, f32, f64)> = stable
        .windows(2)
        .filter_map(|w| {
            Some((
                w[0].spacing,
                w[1].spacing,
                measures::front_difference(w[0], w[1])?,
            ))
        })
        .collect();
    if differences.is_empty() {
        return String::new();
    }
    let mut out = format!(
        "\n{case} / front self-convergence: the RMS relative difference of each run's front from the next finer run's, at the measured times\n\n| spacing (m) | next finer (m) | difference | observed order |\n|---:|---:|---:|---:|\n"
    );
    for (k, &(coarse, fine, d)) in differences.iter().enumerate() {
        let order = k
            .checked_sub(1)
            .map(|previous| differences[previous])
            .filter(|&(_, _, before)| before > 0.0 && d > 0.0)
            .map(|(c0, f0, before)| {
                // Each difference stands at its pair's geometric-mean spacing.
                let (at_before, at) = (
                    (c0 as f64 * f0 as f64).sqrt(),
                    (coarse as f64 * fine as f64).sqrt(),
                );
                (before / d).ln() / (at_before / at).ln()
            });
        out.push_str(&format!(
            "| {coarse} | {fine} | {:.4e} | {} |\n",
            d,
            order.map_or("".to_string(), |o| format!("{o:.2}"))
        ));
    }
    out
}

/// The stable runs of `case` for which no faster run has a smaller error `index`, fastest first.
pub fn pareto_front<'a>(points: &'a [Point], case: &str, index: usize) -> Vec<&'a Point> {
    let mut runs: Vec<&Point> = points
        .iter()
        .filter(|p| p.case == case && p.unstable.is_none())
        .filter(|p| p.errors.get(index).is_some_and(|(_, e)| e.is_finite()))
        .collect();
    runs.sort_by(|a, b| a.wall_seconds.total_cmp(&b.wall_seconds));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for p in runs {
        let e = p.errors[index].1;
        if e < best {
            best = e;
            front.push(p);
        }
    }
    front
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
