//! What the scene shows checked: the camera, the render settings and the surface mesh.

use glam::Vec3;

use super::super::raw::*;
use super::super::validator::Validator;
use super::super::*;
use crate::error::Result;

impl Validator<'_> {
    pub(super) fn camera(&self, camera: &RawCamera) -> Result<Camera> {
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
        let fov = self.bounded("camera.fov_degrees", raw.fov_degrees)?;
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
            width: self.bounded("camera.width", raw.width)?,
            height: self.bounded("camera.height", raw.height)?,
            moves,
        })
    }

    pub(super) fn render(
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
            Some(p) => self.bounded("render.pressure_max", p)?,
            // Hydrostatic pressure of the tallest block, or without gravity the dynamic
            // pressure of the fastest motion.
            None if g > 0.0 => material.rest_density * g * fluid_height,
            None => material.rest_density * default_speed_max * default_speed_max,
        };
        let speed_max = match raw.speed_max {
            Some(s) => self.bounded("render.speed_max", s)?,
            None => default_speed_max,
        };
        let colour_by = match raw.colour_by.as_deref() {
            None => ColourBy::default(),
            Some(name) => self.named(
                "render.colour_by",
                "field",
                name,
                &ColourBy::ALL,
                ColourBy::name,
            )?,
        };
        let range = self.colour_range(raw.range, colour_by, pressure_max, speed_max, material)?;
        let colour_bar = raw.colour_bar.unwrap_or(false);
        if colour_bar && colour_by == ColourBy::Paper {
            return Err(self.invalid(
                "render.colour_bar",
                "the paper's colours blend two fields; a bar goes with colour_by = \"pressure\", \"speed\" or \"density\"",
            ));
        }
        let style = match raw.style.as_deref() {
            None => RenderStyle::default(),
            Some(name) => self.named(
                "render.style",
                "style",
                name,
                &RenderStyle::ALL,
                RenderStyle::name,
            )?,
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
            background: self.background(raw.background)?,
            pressure_max,
            speed_max,
            // A surface is splatted from spheres that overlap their neighbours.
            radius_factor: match raw.radius_factor {
                Some(r) => self.bounded("render.radius_factor", r)?,
                None if style == RenderStyle::Surface => 1.0,
                None => 0.5,
            },
        })
    }

    /// The one of `all` whose name is `name`; else an error at `key` listing the names.
    fn named<T: Copy>(
        &self,
        key: &str,
        what: &str,
        name: &str,
        all: &[T],
        name_of: fn(T) -> &'static str,
    ) -> Result<T> {
        all.iter()
            .copied()
            .find(|&t| name_of(t) == name)
            .ok_or_else(|| {
                let names: Vec<String> =
                    all.iter().map(|&t| format!("\"{}\"", name_of(t))).collect();
                self.invalid(
                    key,
                    format!("unknown {what} {name:?}: use {}", names.join(", ")),
                )
            })
    }

    /// `render.range`: given only with a field to colour by, low below high; by default the
    /// field's natural span.
    fn colour_range(
        &self,
        range: Option<[f32; 2]>,
        colour_by: ColourBy,
        pressure_max: f32,
        speed_max: f32,
        material: &Material,
    ) -> Result<(f32, f32)> {
        Ok(match (range, colour_by) {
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
        })
    }

    /// `render.background`: red, green and blue each between 0 and 1.
    fn background(&self, background: Option<[f32; 3]>) -> Result<Vec3> {
        match background {
            Some(b) => {
                let b = self.finite3("render.background", b)?;
                if !(b.cmpge(Vec3::ZERO).all() && b.cmple(Vec3::ONE).all()) {
                    return Err(self.invalid(
                        "render.background",
                        "needs red, green, blue each between 0 and 1",
                    ));
                }
                Ok(b)
            }
            None => Ok(Vec3::new(0.08, 0.08, 0.1)),
        }
    }

    /// `[surface]`: positive sizes, an iso level between 0 and 1, and only with the output on.
    pub(super) fn surface(
        &self,
        raw: Option<SurfaceSettings>,
        output: Outputs,
    ) -> Result<SurfaceSettings> {
        let Some(s) = raw else {
            return Ok(SurfaceSettings::default());
        };
        if !output.surface {
            return Err(self.invalid(
                "surface",
                "meshes only with [output] surface = true: set it, or leave [surface] out",
            ));
        }
        self.bounded("surface.iso_level", s.iso_level)?;
        self.bounded("surface.cell_size", s.cell_size)?;
        self.bounded("surface.kernel_radius", s.kernel_radius)?;
        self.bounded("surface.smoothing", s.smoothing)?;
        Ok(s)
    }
}
