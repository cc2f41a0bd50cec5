//! Scene validation: every value checked with a message naming the file, the key and what would
//! be valid; each effect's own rules live beside its parameter block (`effects.rs`).

use std::path::Path;

use glam::Vec3;

use super::raw::*;
use super::*;
use crate::error::{Error, Result};

pub(super) struct Validator<'a> {
    pub(super) path: &'a Path,
    pub(super) text: &'a str,
}

impl Validator<'_> {
    pub(crate) fn invalid(&self, key: &str, problem: impl Into<String>) -> Error {
        Error::SceneInvalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            problem: problem.into(),
        }
    }

    pub(crate) fn positive(&self, key: &str, value: f32) -> Result<f32> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, format!("must be a positive number, got {value}")))
        }
    }

    pub(crate) fn non_negative(&self, key: &str, value: f32) -> Result<f32> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(key, format!("must be zero or positive, got {value}")))
        }
    }

    pub(crate) fn finite3(&self, key: &str, v: [f32; 3]) -> Result<Vec3> {
        if v.iter().all(|c| c.is_finite()) {
            Ok(Vec3::from(v))
        } else {
            Err(self.invalid(key, format!("must hold three finite numbers, got {v:?}")))
        }
    }

    pub(crate) fn image_side(&self, key: &str, value: u32) -> Result<u32> {
        if (1..=MAX_IMAGE_SIDE).contains(&value) {
            Ok(value)
        } else {
            Err(self.invalid(
                key,
                format!("must be between 1 and {MAX_IMAGE_SIDE} pixels, got {value}"),
            ))
        }
    }

    /// Types an effect table; errors name the effect, its method and the table's line.
    fn effect<T: serde::de::DeserializeOwned>(
        &self,
        key: &str,
        value: toml::Value,
        methods: &str,
    ) -> Result<T> {
        let method = value
            .get("method")
            .and_then(|m| m.as_str())
            .map(str::to_string);
        T::deserialize(value).map_err(|e| {
            let message = e.to_string().trim_end().replace('\n', " ");
            let at = self
                .text
                .lines()
                .position(|l| l.trim_start().starts_with(&format!("[{key}]")))
                .map(|line| format!(" (table at line {})", line + 1))
                .unwrap_or_default();
            let problem = match method {
                Some(m) if !message.contains("unknown variant") => {
                    format!("with method \"{m}\": {message}{at}")
                }
                _ => format!("{message}{at}; `method` must be one of {methods}"),
            };
            self.invalid(key, problem)
        })
    }

    /// An optional effect table, typed and checked by its own rules.
    fn optional<T: serde::de::DeserializeOwned>(
        &self,
        key: &str,
        value: &Option<toml::Value>,
        methods: &str,
    ) -> Result<Option<T>> {
        value
            .clone()
            .map(|v| self.effect(key, v, methods))
            .transpose()
    }

    fn effects(&self, raw: &RawScene) -> Result<Effects> {
        let pressure: PressureModel = match raw.pressure.clone() {
            Some(v) => self.effect("pressure", v, "yan, ideal_gas, tait, dfsph")?,
            None => {
                return Err(self.invalid(
                    "pressure",
                    "is missing: add a [pressure] table with method = \"yan\" or \"ideal_gas\" and a stiffness",
                ))
            }
        };
        pressure.validate(self)?;
        let viscosity: Option<Viscosity> =
            self.optional("viscosity", &raw.viscosity, "muller, xsph, artificial")?;
        if let Some(v) = &viscosity {
            v.validate(self, &pressure)?;
        }
        let surface_tension: Option<SurfaceTension> =
            self.optional("surface_tension", &raw.surface_tension, "akinci")?;
        if let Some(t) = &surface_tension {
            t.validate(self)?;
        }
        let gravity: Option<Gravity> =
            self.optional("gravity", &raw.gravity, "(none: give `acceleration`)")?;
        if let Some(g) = &gravity {
            g.validate(self)?;
        }
        let damping: Option<Damping> =
            self.optional("damping", &raw.damping, "(none: give `rate` and `until`)")?;
        if let Some(d) = &damping {
            d.validate(self)?;
        }
        let gradient_correction: Option<GradientCorrection> = self.optional(
            "gradient_correction",
            &raw.gradient_correction,
            "particle, symmetric",
        )?;
        if let Some(c) = &gradient_correction {
            c.validate(self)?;
        }
        let boundary: BoundaryMethod = match raw.boundary.clone() {
            Some(v) => self.effect("boundary", v, "impulse, particles, dummy_particles")?,
            None => return Err(self.invalid(
                "boundary",
                "is missing: add a [boundary] table with method = \"impulse\", \"particles\" or \"dummy_particles\"",
            )),
        };
        boundary.validate(self, &pressure)?;
        Ok(Effects {
            pressure,
            viscosity,
            surface_tension,
            gravity,
            damping,
            gradient_correction,
            boundary,
        })
    }

    /// `domain.periodic`: each axis at most once, and a length that holds a whole number of
    /// particle spacings (so the lattice continues across the seam) and at least three kernel
    /// radii (so a particle's neighbour cells across the seam are distinct).
    fn periodic(
        &self,
        axes: &[String],
        domain: Aabb,
        spacing: f32,
        kernel_radius: f32,
    ) -> Result<[bool; 3]> {
        let key = "domain.periodic";
        let mut periodic = [false; 3];
        for name in axes {
            let axis = match name.as_str() {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                other => {
                    return Err(self.invalid(
                        key,
                        format!("names axes \"x\", \"y\" or \"z\", got {other:?}"),
                    ))
                }
            };
            if periodic[axis] {
                return Err(self.invalid(key, format!("names {name:?} twice")));
            }
            periodic[axis] = true;
            let length = domain.size()[axis];
            let layers = length / spacing;
            if (layers - layers.round()).abs() > 1e-3 {
                return Err(self.invalid(
                    key,
                    format!(
                        "needs the domain's {name} length ({length}) to be a whole number of particle spacings ({spacing}), got {layers:.3}"
                    ),
                ));
            }
            if length < 3.0 * kernel_radius - 1e-6 {
                return Err(self.invalid(
                    key,
                    format!(
                        "needs the domain's {name} length ({length}) to be at least three kernel radii ({})",
                        3.0 * kernel_radius
                    ),
                ));
            }
        }
        Ok(periodic)
    }

    fn aabb(&self, key: &str, raw: &RawBox) -> Result<Aabb> {
        let min = self.finite3(&format!("{key}.min"), raw.min)?;
        let max = self.finite3(&format!("{key}.max"), raw.max)?;
        if !(max.cmpgt(min).all()) {
            return Err(self.invalid(
                key,
                format!("needs max > min on every axis, got min {min:?} and max {max:?}"),
            ));
        }
        Ok(Aabb { min, max })
    }

    pub(super) fn scene(&self, raw: RawScene) -> Result<Scene> {
        let name = self.name(&raw)?;
        let domain = self.aabb(
            "domain",
            &RawBox {
                min: raw.domain.min,
                max: raw.domain.max,
            },
        )?;
        let spacing = self.positive("particles.spacing", raw.particles.spacing)?;
        let kernel_radius = self.kernel_radius(&raw.particles, domain, spacing)?;
        let periodic = self.periodic(&raw.domain.periodic, domain, spacing, kernel_radius)?;
        let fluids = self.fluids(&raw.fluids, domain, spacing)?;
        let material = Material {
            rest_density: self.positive("material.rest_density", raw.material.rest_density)?,
        };
        let effects = self.effects(&raw)?;
        self.dfsph_particles(&raw.particles, &effects, kernel_radius / spacing)?;
        let (obstacles, obstacle_lift_speeds) = self.obstacles(&raw, domain, &effects)?;
        let probes = match &raw.probes {
            Some(probes) => Some(
                probes::validate(
                    probes,
                    &probes::ProbeContext {
                        domain,
                        obstacles: &obstacles,
                        boundary_particles: effects.boundary.has_particles(),
                    },
                )
                .map_err(|(key, problem)| self.invalid(&key, problem))?,
            ),
            None => None,
        };
        let (dt, duration, frame_rate) = self.time(&raw.time)?;
        let camera = self.camera(&raw.camera)?;
        let render = self.render(&raw.render, &fluids, &effects, &material, spacing)?;
        let scene = Scene {
            name,
            source: self.path.to_path_buf(),
            domain,
            periodic,
            spacing,
            kernel_radius,
            kernel: raw.particles.kernel,
            gradient: raw.particles.gradient,
            fluids,
            obstacles,
            obstacle_lift_speeds,
            material,
            effects,
            dt,
            adaptive: raw.time.adaptive,
            duration,
            frame_rate,
            camera,
            render,
            outputs: raw.output,
            probes,
            surface: self.surface(raw.surface, raw.output)?,
            frames: None,
        };
        self.runnable(&scene)?;
        Ok(scene)
    }

    /// What only the whole scene shows: that it has fluid, walls to sample when its boundary
    /// is made of particles, and a surface grid of a sane size.
    fn runnable(&self, scene: &Scene) -> Result<()> {
        if scene.fluid_particle_count() == 0 {
            return Err(self.invalid(
                "fluid",
                "holds no particle: the obstacles cover every [[fluid]] block; move the blocks or the obstacles",
            ));
        }
        if scene.effects.boundary.has_particles()
            && scene.periodic.iter().all(|&p| p)
            && scene.obstacles.is_empty()
        {
            return Err(self.invalid(
                "domain.periodic",
                "makes every axis periodic, so there is no wall for the [boundary] particles to sample; keep one axis bounded, or use [boundary] method = \"impulse\"",
            ));
        }
        if scene.outputs.surface {
            let cell = (scene.surface.cell_size * scene.spacing) as f64;
            let size = scene.domain.size().as_dvec3();
            let cells = (size / cell).ceil().element_product();
            if cells > MAX_SURFACE_CELLS {
                return Err(self.invalid(
                    "surface.cell_size",
                    format!(
                        "lays {cells:.3e} cells over the domain, more than the {MAX_SURFACE_CELLS:.0e} a mesh may take; use a larger cell_size (in particle spacings, default {})",
                        SurfaceSettings::default().cell_size
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `[surface]`: positive sizes, an iso level between 0 and 1, and only with the output on.
    fn surface(&self, raw: Option<SurfaceSettings>, output: Outputs) -> Result<SurfaceSettings> {
        let Some(s) = raw else {
            return Ok(SurfaceSettings::default());
        };
        if !output.surface {
            return Err(self.invalid(
                "surface",
                "meshes only with [output] surface = true: set it, or leave [surface] out",
            ));
        }
        if !(s.iso_level > 0.0 && s.iso_level < 1.0) {
            return Err(self.invalid(
                "surface.iso_level",
                format!(
                    "must be a share of the rest density between 0 and 1 (got {})",
                    s.iso_level
                ),
            ));
        }
        self.positive("surface.cell_size", s.cell_size)?;
        self.positive("surface.kernel_radius", s.kernel_radius)?;
        if s.smoothing > 1000 {
            return Err(self.invalid("surface.smoothing", "at most 1000 iterations"));
        }
        Ok(s)
    }

    /// The scene's name, from `name` or else the file's stem: it names the output folder, so
    /// both are held to the same characters and no output path leaves `out/`.
    fn name(&self, raw: &RawScene) -> Result<String> {
        let valid = |name: &str| {
            !name.is_empty()
                && name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        };
        const RULE: &str = "must be letters, digits, '_' or '-' (it names the output folder)";
        match raw.name.clone() {
            Some(name) if valid(&name) => Ok(name),
            Some(name) => Err(self.invalid("name", format!("{RULE}, got {name:?}"))),
            None => {
                let stem = self
                    .path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned());
                match stem {
                    Some(stem) if valid(&stem) => Ok(stem),
                    stem => Err(self.invalid(
                        "name",
                        format!(
                            "is not given, and the file name's stem {:?} cannot stand in for it: a name {RULE}; add a line such as name = \"my_scene\"",
                            stem.unwrap_or_default()
                        ),
                    )),
                }
            }
        }
    }

    fn kernel_radius(&self, particles: &RawParticles, domain: Aabb, spacing: f32) -> Result<f32> {
        let raw = particles;
        let kernel_radius = match (raw.kernel_radius, raw.kernel_radius_factor) {
            (Some(_), Some(_)) => {
                return Err(self.invalid(
                    "particles.kernel_radius",
                    "and `particles.kernel_radius_factor` are both given; give one of them",
                ))
            }
            (Some(h), None) => self.positive("particles.kernel_radius", h)?,
            (None, Some(f)) => self.positive("particles.kernel_radius_factor", f)? * spacing,
            (None, None) => 2.0 * spacing,
        };
        let key = match raw.kernel_radius_factor {
            Some(_) => "particles.kernel_radius_factor",
            None => "particles.kernel_radius",
        };
        if kernel_radius < spacing {
            return Err(self.invalid(
                key,
                format!(
                    "must be at least the spacing ({spacing}) so particles see their neighbours, got {kernel_radius}"
                ),
            ));
        }
        let smallest_side = domain.size().min_element();
        if kernel_radius > smallest_side {
            return Err(self.invalid(
                key,
                format!("must not exceed the domain's smallest side ({smallest_side}), got {kernel_radius}"),
            ));
        }

        Ok(kernel_radius)
    }

    fn fluids(&self, blocks: &[RawFluid], domain: Aabb, spacing: f32) -> Result<Vec<FluidBlock>> {
        if blocks.is_empty() {
            return Err(self.invalid("fluid", "needs at least one [[fluid]] block"));
        }
        let mut fluids = Vec::with_capacity(blocks.len());
        for (i, block) in blocks.iter().enumerate() {
            let key = format!("fluid[{i}]");
            let region = self.aabb(
                &key,
                &RawBox {
                    min: block.min,
                    max: block.max,
                },
            )?;
            let inside = region.min.cmpge(domain.min).all() && region.max.cmple(domain.max).all();
            if !inside {
                return Err(self.invalid(
                    &key,
                    format!(
                        "lies outside the domain: block {:?}..{:?}, domain {:?}..{:?}",
                        region.min, region.max, domain.min, domain.max
                    ),
                ));
            }
            if region.size().min_element() < spacing {
                return Err(self.invalid(
                    &key,
                    format!("is thinner than one particle spacing ({spacing}) on some axis"),
                ));
            }
            let velocity = self.finite3(&format!("{key}.velocity"), block.velocity)?;
            // Blocks may meet; where they overlap the lattices would double the density.
            let tolerance = 1e-3 * spacing;
            if let Some(j) = fluids.iter().position(|other: &FluidBlock| {
                (region.max.min(other.region.max) - region.min.max(other.region.min))
                    .cmpgt(Vec3::splat(tolerance))
                    .all()
            }) {
                let (lo, hi) = (
                    region.min.max(fluids[j].region.min),
                    region.max.min(fluids[j].region.max),
                );
                return Err(self.invalid(
                    &key,
                    format!(
                        "overlaps fluid[{j}] in {lo:?}..{hi:?}, which would start there at twice the rest density; let the blocks meet without overlapping"
                    ),
                ));
            }
            fluids.push(FluidBlock { region, velocity });
        }
        let lattice: f64 = fluids
            .iter()
            .map(|b| {
                let size = b.region.size().as_dvec3() / spacing as f64;
                size.floor().max(glam::DVec3::ONE).element_product()
            })
            .sum();
        if lattice > MAX_PARTICLES as f64 {
            return Err(self.invalid(
                "particles.spacing",
                format!("fills the [[fluid]] blocks with {lattice:.3e} particles, more than the {MAX_PARTICLES} a scene may hold; use a larger spacing"),
            ));
        }

        Ok(fluids)
    }

    /// DFSPH's own limits on the particles.
    fn dfsph_particles(
        &self,
        particles: &RawParticles,
        effects: &Effects,
        kernel_ratio: f32,
    ) -> Result<()> {
        let raw = particles;
        // DFSPH's unrelaxed Jacobi solves lose their footing in wider neighbourhoods: the tank
        // blows up within 0.02 s at 2.5 spacings (the divergence solve, and the incompressible
        // density solve; measured, docs/validation.md).
        if effects.pressure.dfsph().is_some() && kernel_ratio > MAX_DFSPH_KERNEL_RATIO + 1e-4 {
            let key = if raw.kernel_radius.is_some() {
                "particles.kernel_radius"
            } else {
                "particles.kernel_radius_factor"
            };
            return Err(self.invalid(
                key,
                format!(
                    "may be at most {MAX_DFSPH_KERNEL_RATIO} particle spacings with [pressure] method = \"dfsph\" (its Jacobi solves diverge in wider neighbourhoods), got {kernel_ratio:.3} spacings"
                ),
            ));
        }
        Ok(())
    }

    /// The obstacle boxes and their lift speeds.
    fn obstacles(
        &self,
        raw: &RawScene,
        domain: Aabb,
        effects: &Effects,
    ) -> Result<(Vec<Aabb>, Vec<f32>)> {
        let mut obstacles = Vec::new();
        let mut lift_speeds = Vec::new();
        for (i, raw_obstacle) in raw.obstacles.iter().enumerate() {
            let key = format!("obstacle[{i}]");
            let raw_box = RawBox {
                min: raw_obstacle.min,
                max: raw_obstacle.max,
            };
            let b = self.aabb(&key, &raw_box)?;
            let lift_key = format!("{key}.lift_speed");
            let lift_speed = match raw_obstacle.lift_speed {
                None => 0.0,
                Some(v) => self.non_negative(&lift_key, v)?,
            };
            if lift_speed > 0.0 {
                // The shaders take the lift from the clock of adaptive runs.
                if raw.time.adaptive.is_none() {
                    return Err(self.invalid(
                        &lift_key,
                        "needs an adaptive step: add [time.adaptive] (a lifted obstacle moves with the simulated time the adaptive clock keeps)",
                    ));
                }
                if effects.pressure.dfsph().is_some() {
                    return Err(self.invalid(
                        &lift_key,
                        "is not supported with [pressure] method = \"dfsph\": use a WCSPH equation of state (\"tait\" or \"ideal_gas\"), or a static obstacle",
                    ));
                }
            }
            if !(b.min.cmpge(domain.min).all() && b.max.cmple(domain.max).all()) {
                return Err(self.invalid(&key, "lies outside the domain"));
            }
            if !effects.boundary.has_particles() {
                return Err(self.invalid(
                    &key,
                    "needs a boundary made of particles: set [boundary] method = \"dummy_particles\" or \"particles\"",
                ));
            }
            if obstacles.len() == MAX_OBSTACLES {
                return Err(self.invalid(&key, format!("at most {MAX_OBSTACLES} obstacles")));
            }
            obstacles.push(b);
            lift_speeds.push(lift_speed);
        }

        Ok((obstacles, lift_speeds))
    }

    /// `[time]`: (dt, duration, frame rate), with `[time.adaptive]` checked.
    fn time(&self, time: &RawTime) -> Result<(f32, f32, f32)> {
        let raw = time;
        let dt = self.positive("time.dt", raw.dt)?;
        let duration = self.non_negative("time.duration", raw.duration)?;
        let frame_rate = self.positive("time.frame_rate", raw.frame_rate)?;
        if dt > 1.0 / frame_rate {
            return Err(self.invalid(
                "time.dt",
                format!(
                    "must not exceed one frame (1 / time.frame_rate = {}), got {dt}",
                    1.0 / frame_rate
                ),
            ));
        }

        if let Some(a) = raw.adaptive {
            for (key, v) in [
                ("time.adaptive.cfl", a.cfl),
                ("time.adaptive.force_factor", a.force_factor),
                ("time.adaptive.viscous_factor", a.viscous_factor),
            ] {
                if !(v > 0.0 && v <= 1.0) {
                    return Err(self.invalid(key, format!("must be in (0, 1], got {v}")));
                }
            }
            let min_dt = self.positive("time.adaptive.min_dt", a.min_dt)?;
            if min_dt > dt {
                return Err(self.invalid(
                    "time.adaptive.min_dt",
                    format!("must not exceed time.dt ({dt}), got {min_dt}"),
                ));
            }
        }

        let frames = duration as f64 * frame_rate as f64;
        if frames >= u32::MAX as f64 {
            return Err(self.invalid(
                "time.duration",
                format!("gives {frames:.3e} frames at time.frame_rate = {frame_rate}; a run has at most {} frames", u32::MAX - 1),
            ));
        }
        let steps_per_frame = 1.0 / (frame_rate as f64 * dt as f64);
        if steps_per_frame > MAX_STEPS_PER_FRAME {
            return Err(self.invalid(
                "time.dt",
                format!("gives {steps_per_frame:.3e} steps a frame at time.frame_rate = {frame_rate}; a frame takes at most {MAX_STEPS_PER_FRAME:.0}"),
            ));
        }
        Ok((dt, duration, frame_rate))
    }

    fn camera(&self, camera: &RawCamera) -> Result<Camera> {
        let raw = camera;
        let position = self.finite3("camera.position", raw.position)?;
        let target = self.finite3("camera.target", raw.target)?;
        let up = self.finite3("camera.up", raw.up)?;
        let forward = target - position;
        if forward.length() < 1e-6 {
            return Err(self.invalid("camera.target", "must differ from camera.position"));
        }
        if forward.normalize().cross(up).length() < 1e-4 {
            return Err(self.invalid("camera.up", "must not be parallel to the viewing direction"));
        }
        let fov = raw.fov_degrees;
        if !(fov > 1.0 && fov < 179.0) {
            return Err(self.invalid(
                "camera.fov_degrees",
                format!("must be between 1 and 179 degrees, got {fov}"),
            ));
        }
        let moves = camera_moves::validate(&raw.keys, raw.orbit.as_ref(), up)
            .map_err(|(key, problem)| self.invalid(&key, problem))?;
        // A path starts at its first key.
        let (position, target) = match &moves {
            CameraMoves::Keys(keys) => (keys[0].position, keys[0].target),
            _ => (position, target),
        };
        Ok(Camera {
            position,
            target,
            up,
            fov_degrees: fov,
            width: self.image_side("camera.width", raw.width)?,
            height: self.image_side("camera.height", raw.height)?,
            moves,
        })
    }

    fn render(
        &self,
        raw: &RawRender,
        fluids: &[FluidBlock],
        effects: &Effects,
        material: &Material,
        spacing: f32,
    ) -> Result<RenderSettings> {
        // Colour scales default to the hydrostatic pressure and free-fall speed of the tallest block.
        let fluid_height = fluids
            .iter()
            .map(|f| f.region.size().y)
            .fold(0.0f32, f32::max)
            .max(spacing);
        let g = effects.gravity_vector().length();
        let fastest_block = fluids
            .iter()
            .map(|f| f.velocity.length())
            .fold(0.0f32, f32::max);
        let default_speed_max = (2.0 * g * fluid_height)
            .sqrt()
            .max(1.5 * fastest_block)
            .max(0.1);
        let pressure_max = match raw.pressure_max {
            Some(p) => self.positive("render.pressure_max", p)?,
            // Hydrostatic pressure of the tallest block, or without gravity the dynamic
            // pressure of the fastest motion.
            None if g > 0.0 => material.rest_density * g * fluid_height,
            None => material.rest_density * default_speed_max * default_speed_max,
        };
        let speed_max = match raw.speed_max {
            Some(s) => self.positive("render.speed_max", s)?,
            None => default_speed_max,
        };
        let colour_by = match raw.colour_by.as_deref() {
            None | Some("paper") => ColourBy::Paper,
            Some("pressure") => ColourBy::Pressure,
            Some("speed") => ColourBy::Speed,
            Some("density") => ColourBy::Density,
            Some(other) => {
                return Err(self.invalid(
                    "render.colour_by",
                    format!("unknown field {other:?}: use \"paper\", \"pressure\", \"speed\" or \"density\""),
                ))
            }
        };
        let range = match (raw.range, colour_by) {
            (Some(_), ColourBy::Paper) => {
                return Err(self.invalid(
                    "render.range",
                    "the paper's colours use pressure_max and speed_max; a range goes with colour_by = \"pressure\", \"speed\" or \"density\"",
                ))
            }
            (Some([lo, hi]), _) if lo.is_finite() && hi.is_finite() && hi > lo => (lo, hi),
            (Some([lo, hi]), _) => {
                return Err(self.invalid(
                    "render.range",
                    format!("must be [low, high] with low below high (got [{lo}, {hi}])"),
                ))
            }
            (None, ColourBy::Pressure) => (0.0, pressure_max),
            (None, ColourBy::Speed | ColourBy::Paper) => (0.0, speed_max),
            // One percent either way: a weakly compressible fluid's range.
            (None, ColourBy::Density) => {
                (0.99 * material.rest_density, 1.01 * material.rest_density)
            }
        };
        let colour_bar = raw.colour_bar.unwrap_or(false);
        if colour_bar && colour_by == ColourBy::Paper {
            return Err(self.invalid(
                "render.colour_bar",
                "the paper's colours blend two fields; a bar goes with colour_by = \"pressure\", \"speed\" or \"density\"",
            ));
        }
        let style = match raw.style.as_deref() {
            None | Some("particles") => RenderStyle::Particles,
            Some("surface") => RenderStyle::Surface,
            Some(other) => {
                return Err(self.invalid(
                    "render.style",
                    format!("unknown style {other:?}: use \"particles\" or \"surface\""),
                ))
            }
        };
        let tint = raw.tint.unwrap_or(false);
        if tint && style != RenderStyle::Surface {
            return Err(self.invalid(
                "render.tint",
                "tints the surface style's water; with style = \"particles\" the spheres already take the colour_by colours (set style = \"surface\" or drop tint)",
            ));
        }
        Ok(RenderSettings {
            colour_by,
            range,
            colour_bar,
            style,
            surface_depth: fluid_height,
            tank: raw.tank.unwrap_or(style == RenderStyle::Surface),
            tint,
            background: match raw.background {
                Some(b) => {
                    let b = self.finite3("render.background", b)?;
                    if !(b.cmpge(Vec3::ZERO).all() && b.cmple(Vec3::ONE).all()) {
                        return Err(self.invalid(
                            "render.background",
                            "needs red, green, blue each between 0 and 1",
                        ));
                    }
                    b
                }
                None => Vec3::new(0.08, 0.08, 0.1),
            },
            pressure_max,
            speed_max,
            // A surface is splatted from spheres that overlap their neighbours.
            radius_factor: match raw.radius_factor {
                Some(r) => self.positive("render.radius_factor", r)?,
                None if style == RenderStyle::Surface => 1.0,
                None => 0.5,
            },
        })
    }
}
