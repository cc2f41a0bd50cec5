//! `[render]` as validated: how the frames are drawn, the style and what the colours show.

use glam::Vec3;

#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    pub background: Vec3,
    pub pressure_max: f32,
    pub speed_max: f32,
    pub radius_factor: f32,
    /// What the particles' colour shows.
    pub colour_by: ColourBy,
    /// The single field's range, low to high end of the colour map (`colour_by` other than
    /// `paper`).
    pub range: (f32, f32),
    /// A colour bar with its range on the right of each frame.
    pub colour_bar: bool,
    /// Spheres (the paper's picture) or a screen-space fluid surface.
    pub style: RenderStyle,
    /// The height of the tallest fluid block: the surface style's depth scale.
    pub surface_depth: f32,
    /// Draw the tank: its checkered floor and the walls behind the fluid.
    pub tank: bool,
    /// The surface style's water takes the colour_by colours of the fluid along each ray.
    pub tint: bool,
}

/// `[render] style`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, schemars::JsonSchema)]
#[schemars(rename_all = "snake_case")]
pub enum RenderStyle {
    /// Each particle a shaded sphere.
    #[default]
    Particles,
    /// The fluid's surface, from the spheres' depth filtered and shaded.
    Surface,
}

impl RenderStyle {
    pub const ALL: [RenderStyle; 2] = [RenderStyle::Particles, RenderStyle::Surface];

    pub fn name(self) -> &'static str {
        match self {
            RenderStyle::Particles => "particles",
            RenderStyle::Surface => "surface",
        }
    }
}

/// `[render] colour_by`: the paper's two-field gradient, or one exported field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, schemars::JsonSchema)]
#[schemars(rename_all = "snake_case")]
pub enum ColourBy {
    /// The paper's: pressure and speed blended.
    #[default]
    Paper,
    /// Each particle's pressure over `range` (or 0 to `pressure_max`).
    Pressure,
    /// Each particle's speed over `range` (or 0 to `speed_max`).
    Speed,
    /// Each particle's density over `range` (or rho0 within 1% either way).
    Density,
}

impl ColourBy {
    pub const ALL: [ColourBy; 4] = [
        ColourBy::Paper,
        ColourBy::Pressure,
        ColourBy::Speed,
        ColourBy::Density,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ColourBy::Paper => "paper",
            ColourBy::Pressure => "pressure",
            ColourBy::Speed => "speed",
            ColourBy::Density => "density",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            ColourBy::Paper => "",
            ColourBy::Pressure => "Pa",
            ColourBy::Speed => "m/s",
            ColourBy::Density => "kg/m^3",
        }
    }

    /// Its number in shaders/render/impostor.wgsl (`RenderParams.colour_by`).
    pub fn shader_id(self) -> u32 {
        self as u32
    }
}
