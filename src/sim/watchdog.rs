//! The run-time watchdog. After each output frame a GPU pass (passes/watchdog.rs) reduces the
//! state to a 64-byte report; this module turns it into a verdict: non-finite values, particles
//! far outside the domain, or a time step that broke the CFL condition over the frame. The
//! report also counts the particles integrate's clamp moved during the frame (guard events).

use bytemuck::{Pod, Zeroable};

use crate::sim::params::{Particle, SimParams, Specialisation};

/// Courant number dt (c + v_max) / h above which explicit SPH is no longer stable.
pub const COURANT_LIMIT: f32 = 1.0;

/// The GPU's reduced report, laid out as `Report` in shaders/passes/watchdog.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct WatchdogReport {
    pub non_finite: u32,
    pub outside: u32,
    /// Smallest id among the bad particles (u32::MAX when none).
    pub first_bad: u32,
    pub max_speed_bits: u32,
    pub max_density_bits: u32,
    /// Particles integrate's box or obstacle clamp moved since the last report (with particle
    /// walls a guard that should never act; for the impulse boundary its collisions).
    pub guard_events: u32,
    /// The lowest id the guard moved in the frame, and where that particle is at its end, and
    /// its speed (one id, whatever order the GPU ran the particles in).
    pub guard_lowest_id: u32,
    pub guard_lowest_position: [f32; 3],
    pub guard_lowest_speed: f32,
    /// Particles removed so far (left a domain without walls).
    pub removed: u32,
    pub _pad: [u32; 4],
}

impl WatchdogReport {
    pub const EMPTY: Self = Self {
        non_finite: 0,
        outside: 0,
        first_bad: u32::MAX,
        max_speed_bits: 0,
        max_density_bits: 0,
        guard_events: 0,
        guard_lowest_id: 0,
        guard_lowest_position: [0.0; 3],
        guard_lowest_speed: 0.0,
        removed: 0,
        _pad: [0; 4],
    };
}

/// One frame's health.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Health {
    pub non_finite: u32,
    pub outside: u32,
    pub first_bad: Option<u32>,
    /// Over the particles that are finite and inside.
    pub max_speed: f32,
    pub max_density: f32,
    /// Particles the box or obstacle clamp moved over the frame's steps.
    pub guard_events: u32,
    /// The particle with the lowest id the guard moved in the frame, when it moved any.
    pub lowest_guarded: Option<GuardedParticle>,
    /// Particles removed so far, over the run (left a domain without walls).
    pub removed: u32,
    /// The largest step of the frame and its Courant number dt (c + v_max) / h.
    pub dt_max: f32,
    pub courant: f32,
}

/// A particle integrate's guard moved during a frame: where it is at the frame's end and how
/// fast it is going then.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GuardedParticle {
    pub id: u32,
    pub position: [f32; 3],
    pub speed: f32,
}

/// What went wrong in a frame, worst first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Problem {
    NonFinite { count: u32 },
    Outside { count: u32 },
    Cfl { courant: f32 },
}

impl Health {
    pub fn new(report: &WatchdogReport, params: &SimParams, dt_max: f32) -> Self {
        let max_speed = f32::from_bits(report.max_speed_bits);
        Self {
            non_finite: report.non_finite,
            outside: report.outside,
            first_bad: (report.first_bad != u32::MAX).then_some(report.first_bad),
            max_speed,
            max_density: f32::from_bits(report.max_density_bits),
            guard_events: report.guard_events,
            removed: report.removed,
            lowest_guarded: (report.guard_events > 0).then_some(GuardedParticle {
                id: report.guard_lowest_id,
                position: report.guard_lowest_position,
                speed: report.guard_lowest_speed,
            }),
            dt_max,
            courant: dt_max * (params.eos_speed_of_sound + max_speed) / params.h,
        }
    }

    pub fn problem(&self) -> Option<Problem> {
        if self.non_finite > 0 {
            Some(Problem::NonFinite {
                count: self.non_finite,
            })
        } else if self.outside > 0 {
            Some(Problem::Outside {
                count: self.outside,
            })
        } else if self.courant > COURANT_LIMIT {
            Some(Problem::Cfl {
                courant: self.courant,
            })
        } else {
            None
        }
    }

    /// What went wrong, the first bad (or the fastest) particle, and the likely cause, from the
    /// frame's state (read back only now that the frame failed).
    pub fn diagnose(
        &self,
        params: &SimParams,
        spec: &Specialisation,
        particles: &[Particle],
    ) -> (String, String) {
        let problem = self.problem();
        let culprit = match self.first_bad {
            Some(id) => particles.iter().find(|p| p.id == id),
            None => particles
                .iter()
                .filter(|p| !p.speed().is_nan())
                .max_by(|a, b| a.speed().total_cmp(&b.speed())),
        };
        let who = culprit
            .map(|p| {
                format!(
                    "particle {} at {:?} with velocity {:?}, density {}",
                    p.id, p.position, p.velocity, p.density
                )
            })
            .unwrap_or_else(|| "no particle found".into());
        let c = params.eos_speed_of_sound;
        let cfl = format!(
            "Courant number dt (c + v_max) / h = {:.2} (dt {:.3e} s, c {c:.3} m/s, v_max {:.3} m/s, h {} m)",
            self.courant, self.dt_max, self.max_speed, params.h
        );
        let what = match problem {
            Some(Problem::NonFinite { count }) => {
                format!("{count} particles hold non-finite values; the first is {who}")
            }
            Some(Problem::Outside { count }) => format!(
                "{count} particles are more than a kernel radius outside the domain; the first is {who}"
            ),
            Some(Problem::Cfl { .. }) => {
                format!("the CFL condition is broken; the fastest is {who}")
            }
            None => "no problem".into(),
        };
        let remedy = if spec.adaptive {
            "a lower `time.adaptive.cfl` or `force_factor` did not suffice within the retries; soften the scene (speed of sound, viscosity) or lower `time.adaptive.min_dt`"
        } else {
            "lower `time.dt` or use [time.adaptive]"
        };
        // Explicit Müller viscosity is stable only below 0.125 h^2 / nu.
        let viscous_limit = (spec.viscosity == 1 && params.viscosity_strength > 0.0)
            .then(|| 0.125 * params.h * params.h * params.rest_density / params.viscosity_strength);
        let cause = match problem {
            None => String::new(),
            _ if viscous_limit.is_some_and(|limit| self.dt_max > limit) => format!(
                "the explicit viscosity (mu = {}) needs steps below 0.125 h^2 / nu = {:.3e} s, the step was {:.3e} s; {remedy}",
                params.viscosity_strength,
                viscous_limit.unwrap_or(0.0),
                self.dt_max
            ),
            Some(Problem::Cfl { .. }) if self.max_speed > 10.0 * c => format!(
                "the flow blew up (speeds of {:.3e} m/s against a speed of sound of {c:.3} m/s): {cfl}; {remedy}",
                self.max_speed
            ),
            Some(Problem::Cfl { .. }) => format!(
                "the time step is too large for the flow: {cfl} > {COURANT_LIMIT}; {remedy}"
            ),
            Some(_) if self.courant > COURANT_LIMIT => format!(
                "the time step broke the CFL condition before the state blew up: {cfl}; {remedy}"
            ),
            Some(_) => format!(
                "forces too stiff for the step ({cfl}; largest density {:.1} x rho0); {remedy}",
                self.max_density / params.rest_density
            ),
        };
        (what, cause)
    }
}
