//! `[boundary]`: how the domain box and the obstacles hold the fluid, each method with its own
//! parameters and rules.

use serde::Deserialize;

use super::super::validator::Validator;
use super::*;
use crate::error::Result;

/// `[boundary]`: how the domain box holds the fluid (required).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum BoundaryMethod {
    /// The paper's: impulse collisions with damping plus a pseudo wall particle in the density.
    Impulse(ImpulseBoundary),
    /// Akinci et al. 2012: the walls (and `[[obstacle]]` boxes) sampled with boundary particles,
    /// each with its own volume, contributing to density and pressure force, with friction
    /// through a viscosity term.
    Particles(ParticleBoundary),
    /// Adami, Hu & Adams 2012: dummy particles on the fluid lattice, one kernel radius deep in
    /// the walls and obstacles, whose pressure (with the hydrostatic term) and density are
    /// extrapolated from the fluid around them every step, so they push back as fluid would.
    DummyParticles(DummyBoundary),
}

/// `[boundary] method = "dummy_particles"`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DummyBoundary {
    /// The wall velocity the viscosity sees: `free` (no viscous term against the walls, the
    /// default) or `no` (Adami's extrapolated velocity, 2 v_wall - v_fluid, for the scene's
    /// viscosity method).
    #[serde(default)]
    pub slip: Slip,
    /// How each wall particle gets its pressure: `conservative` (the default) or `extrapolated`
    /// (Adami et al. 2012).
    #[serde(default)]
    pub pressure: WallPressure,
    /// The wall faces' contact stops a particle coming at a face up to this fraction of the
    /// speed of sound (default `FACE_CONTACT_SPEED`). A soft equation of
    /// state, whose c is only a few times the fastest flow, needs more; the contact's period
    /// over 2 pi is `FACE_CONTACT_RANGE` spacings over (this c), which the step must resolve.
    #[serde(default = "default_face_contact_speed")]
    #[schemars(extend("exclusiveMinimum" = 0, "maximum" = 1))]
    pub face_contact_speed: f32,
}

/// The face contact's default stiffness as a speed, over the speed of sound (`[boundary]
/// face_contact_speed`): it stops a particle coming at the face up to this speed (scenes take c
/// about ten times the fastest flow), and is soft enough that a step the CFL condition allows
/// resolves it (its period over 2 pi, d0 / (this c), is 1.6 spacings over c; the step is at
/// most 0.8 spacings over c at CFL 0.4).
pub const FACE_CONTACT_SPEED: f32 = 0.25;

fn default_face_contact_speed() -> f32 {
    FACE_CONTACT_SPEED
}

impl Default for DummyBoundary {
    fn default() -> Self {
        DummyBoundary {
            slip: Slip::default(),
            pressure: WallPressure::default(),
            face_contact_speed: default_face_contact_speed(),
        }
    }
}

/// The pressure of a dummy wall particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WallPressure {
    /// The equation of state at the density its fluid neighbours give it, measured against
    /// what a resting lattice filling the domain would give (rho_w = rho0 sum_f m W / rest):
    /// each wall particle then stores compression energy like a fluid particle, so the pressure
    /// force between fluid and walls is the gradient of one energy and a closed box keeps its
    /// energy.
    #[default]
    Conservative,
    /// Adami, Hu & Adams 2012, eqs. 27-28: the Shepard-interpolated pressure of the fluid around
    /// it plus the hydrostatic term, rho_w from the inverted equation of state. Not the
    /// gradient of an energy: measured to gain energy in a sloshing box (docs/validation.md).
    Extrapolated,
}

impl WallPressure {
    pub fn name(self) -> &'static str {
        match self {
            WallPressure::Conservative => "conservative",
            WallPressure::Extrapolated => "extrapolated",
        }
    }
}

/// How the fluid slides along dummy-particle walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Slip {
    #[default]
    Free,
    No,
}

impl Slip {
    pub fn name(self) -> &'static str {
        match self {
            Slip::Free => "free",
            Slip::No => "no",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ParticleBoundary {
    /// Viscosity coefficient between fluid and walls (as the Müller mu; 0 = free slip, the
    /// default).
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub friction: f32,
    /// Factor on Akinci's per-sample volume psi_b = rho0 / sum_k W_bk. Default: calibrated so a
    /// lattice layer at a flat wall has rest density (1.0 is Akinci's plain volume, which
    /// over-counts a single layer of samples at a flat wall). Under `sampling = "lattice"`,
    /// a factor on the fluid particle's mass (default 1).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub volume_scale: Option<f32>,
    /// Where the samples lie: `surface` (the default) is Akinci's one layer on each wall face;
    /// `lattice` continues the fluid lattice through the walls one kernel radius deep, each sample
    /// weighing as a fluid particle, so a wall, edge or corner gives a resting fluid both the
    /// density and the density gradient of the fluid it replaces.
    #[serde(default)]
    pub sampling: BoundarySampling,
    /// The pressure DFSPH's solves give the samples (lattice samples only): `mirrored` (the
    /// default), each fluid particle's own mirrored onto them; `solved`, each sample a wall
    /// particle held to the rest density by a stiffness of its own, solved with the fluid's, so
    /// the walls push back with their own pressure.
    #[serde(default)]
    pub pressure: SamplePressure,
}

/// The pressure of `[boundary] method = "particles"` samples under DFSPH.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SamplePressure {
    #[default]
    Mirrored,
    Solved,
}

/// How `[boundary] method = "particles"` places its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BoundarySampling {
    #[default]
    Surface,
    Lattice,
}

impl BoundarySampling {
    pub fn name(self) -> &'static str {
        match self {
            BoundarySampling::Surface => "surface",
            BoundarySampling::Lattice => "lattice",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ImpulseBoundary {
    /// Fraction of the normal velocity kept after a wall impulse (0 = fully damped); default 0.3.
    #[serde(default = "default_restitution")]
    #[schemars(range(min = 0, max = 1))]
    pub restitution: f32,
    /// The pseudo wall particle's strength: one particle's density per wall within h, times
    /// this. Default: calibrated so a lattice layer at a flat wall has rest density (the paper
    /// used 4).
    #[schemars(range(min = 0))]
    pub wall_density_scale: Option<f32>,
}

impl BoundaryMethod {
    pub fn method(&self) -> &'static str {
        match self {
            BoundaryMethod::Impulse(_) => "impulse",
            BoundaryMethod::Particles(_) => "particles",
            BoundaryMethod::DummyParticles(_) => "dummy_particles",
        }
    }

    /// Whether the boundary is made of particles (Akinci samples or dummy particles), which
    /// obstacles need.
    pub fn has_particles(&self) -> bool {
        !matches!(self, BoundaryMethod::Impulse(_))
    }
}

impl BoundaryMethod {
    pub(in crate::scene) fn validate(&self, v: &Validator, pressure: &PressureModel) -> Result<()> {
        match self {
            BoundaryMethod::Impulse(b) => {
                v.bounded("boundary.restitution", b.restitution)?;
                if let Some(scale) = b.wall_density_scale {
                    v.bounded("boundary.wall_density_scale", scale)?;
                }
            }
            BoundaryMethod::Particles(b) => {
                v.bounded("boundary.friction", b.friction)?;
                if b.pressure == SamplePressure::Solved
                    && (pressure.dfsph().is_none() || b.sampling != BoundarySampling::Lattice)
                {
                    return Err(v.invalid(
                        "boundary.pressure",
                        "\"solved\" gives lattice samples a pressure of their own in DFSPH's solves: it needs [pressure] method = \"dfsph\" and sampling = \"lattice\"; \"mirrored\" (the default) works with any",
                    ));
                }
                if let Some(scale) = b.volume_scale {
                    v.bounded("boundary.volume_scale", scale)?;
                }
            }
            BoundaryMethod::DummyParticles(d) => {
                v.bounded("boundary.face_contact_speed", d.face_contact_speed)?;
                if pressure.dfsph().is_some() {
                    return Err(v.invalid(
                        "boundary.method",
                        "\"dummy_particles\" extrapolates the pressure of an equation of state; with [pressure] method = \"dfsph\" use method = \"particles\" with sampling = \"lattice\"",
                    ));
                }
            }
        }
        Ok(())
    }
}
