//! Scene validation: every value checked with a message naming the file, the key and what would
//! be valid; each effect's own rules live beside its parameter block (`effects.rs`).

use super::raw::*;
use super::*;
use crate::error::Result;

mod geometry;
mod view;

impl Validator<'_> {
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

    pub(super) fn scene(&self, raw: RawScene) -> Result<Scene> {
        let name = self.name(&raw)?;
        let domain = self.aabb(
            "domain",
            &RawBox {
                min: raw.domain.min,
                max: raw.domain.max,
            },
        )?;
        let spacing = self.bounded("particles.spacing", raw.particles.spacing)?;
        let kernel_radius = self.kernel_radius(&raw.particles, domain, spacing)?;
        let periodic = self.periodic(&raw.domain.periodic, domain, spacing, kernel_radius)?;
        let fluids = self.fluids(&raw.fluids, domain, spacing)?;
        let material = Material {
            rest_density: self.bounded("material.rest_density", raw.material.rest_density)?,
        };
        let effects = self.effects(&raw)?;
        self.dfsph_particles(&raw.particles, &effects, kernel_radius / spacing)?;
        let (obstacles, obstacle_lift_speeds) = self.obstacles(&raw, domain, &effects)?;
        let solids = super::solid::validate(
            self,
            &raw.solids,
            domain,
            &effects,
            kernel_radius,
            raw.time.adaptive.is_some(),
        )?;
        let damping_zones = super::damping_zone::validate(self, &raw.damping_zones, domain)?;
        let probes = match &raw.probes {
            Some(probes) => Some(
                probes::validate(
                    probes,
                    &probes::ProbeContext {
                        domain,
                        obstacles: &obstacles,
                        boundary_particles: effects.boundary.has_particles(),
                        interval_bound: super::schema::bound_in(self.schema, "probes.interval"),
                    },
                )
                .map_err(|(key, problem)| self.invalid(&key, problem))?,
            ),
            None => None,
        };
        let (dt, duration, frame_rate) = self.time(&raw.time)?;
        super::solid_paths::check(
            self,
            &solids,
            (domain, periodic),
            duration as f64,
            (spacing, kernel_radius),
        )?;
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
            solids,
            damping_zones,
            domain_walls: raw.domain.walls,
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
        if scene.effects.boundary.has_particles() && !scene.has_walls() {
            let (key, problem) = if scene.domain_walls {
                ("domain.periodic", "makes every axis periodic, so there is no wall for the [boundary] particles to sample; keep one axis bounded, or use [boundary] method = \"impulse\"")
            } else {
                ("domain.walls", "is false and no obstacle or mesh stands in the domain, so there is no wall for the [boundary] particles to sample; keep the domain's walls, or add one")
            };
            return Err(self.invalid(key, problem));
        }
        if !scene.domain_walls && !scene.effects.boundary.has_particles() {
            return Err(self.invalid(
                "domain.walls",
                "= false needs a boundary made of particles (the impulse boundary is the domain's own faces)",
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
            (Some(h), None) => self.bounded("particles.kernel_radius", h)?,
            (None, Some(f)) => self.bounded("particles.kernel_radius_factor", f)? * spacing,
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

    /// `[time]`: (dt, duration, frame rate), with `[time.adaptive]` checked.
    fn time(&self, time: &RawTime) -> Result<(f32, f32, f32)> {
        let raw = time;
        let dt = self.bounded("time.dt", raw.dt)?;
        let duration = self.bounded("time.duration", raw.duration)?;
        let frame_rate = self.bounded("time.frame_rate", raw.frame_rate)?;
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
            self.bounded("time.adaptive.cfl", a.cfl)?;
            self.bounded("time.adaptive.force_factor", a.force_factor)?;
            self.bounded("time.adaptive.viscous_factor", a.viscous_factor)?;
            let min_dt = self.bounded("time.adaptive.min_dt", a.min_dt)?;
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
}
