//! The plan in words: what each pass applies, as `wgsph run --plan` prints it. The decisions
//! are the plan's (`super`); this only describes them.

use super::*;

/// What integrate's guard does, and where: it counts every particle it moves (the watchdog
/// reports them per frame), since with particle walls it should never act.
fn guard_description(scene: &Scene, place: &str) -> String {
    let mut text = if scene.domain_walls {
        format!("guard: clamp into the box {place} (counted)")
    } else {
        "the domain has no walls: a particle that leaves it is removed (parked out of every neighbour's reach and every output; counted)".to_string()
    };
    if !scene.obstacles.is_empty() {
        text.push_str(&format!(
            ", and out of {} obstacle box(es)",
            scene.obstacles.len()
        ));
        let lifted: Vec<String> = scene
            .obstacle_lift_speeds
            .iter()
            .filter(|&&v| v > 0.0)
            .map(|v| format!("{v} m/s"))
            .collect();
        if !lifted.is_empty() {
            // The boundary's walks leave out what a lifted box has risen off (boundary_lift.wgsl).
            text.push_str(&format!(
                " ({} lifted from t = 0 at {}, their wall particles below the risen box left out of every boundary sum)",
                lifted.len(),
                lifted.join(", ")
            ));
        }
    }
    text
}

/// What density, forces, the velocity update and integrate apply, in words, before the
/// boundary's share.
pub(super) struct StageProse {
    pub(super) density: Vec<String>,
    pub(super) forces: Vec<String>,
    /// Gravity and damping: integrate's, or with DFSPH dfsph_predict's.
    pub(super) velocity: Vec<String>,
    pub(super) integrate: Vec<String>,
}

pub(super) fn stage_prose(scene: &Scene) -> StageProse {
    let effects = &scene.effects;
    let pressure = &effects.pressure;
    let dfsph = pressure.dfsph();
    let mut density = vec![match scene.kernel {
        crate::scene::SmoothingKernel::Muller => {
            "density (W_poly6 over the neighbours, listed for the passes after it)".to_string()
        }
        crate::scene::SmoothingKernel::Wendland => {
            "density (Wendland C2 over the neighbours, listed for the passes after it)".to_string()
        }
    }];
    let axes: Vec<&str> = ["x", "y", "z"]
        .iter()
        .zip(scene.periodic)
        .filter(|(_, p)| *p)
        .map(|(a, _)| *a)
        .collect();
    if !axes.is_empty() {
        density.push(format!(
            "periodic along {}: neighbours across the seam",
            axes.join(", ")
        ));
    }
    let (equation_of_state, pressure_force) = pressure_prose(scene);
    density.push(equation_of_state);
    let mut forces = vec![pressure_force];
    forces.extend(effects.viscosity.map(|v| viscosity_prose(scene, v)));
    if let Some(t) = effects.surface_tension {
        forces.push(format!(
            "surface tension: akinci (gamma = {}; cohesion + curvature)",
            t.gamma()
        ));
    }
    if scene.adaptive.is_some() {
        // The adaptive step's statistics come from the pass that has both values at hand.
        forces.push("largest speed and acceleration for the time step (atomic max)".into());
    }
    // Gravity and damping advance the velocity: in integrate, or with DFSPH in dfsph_predict
    // (before the constant-density solve), where integrate only moves the particles.
    let mut velocity = Vec::new();
    if let Some(g) = effects.gravity {
        velocity.push(format!("gravity {:?} m/s^2", g.acceleration));
    }
    if let Some(d) = effects.damping {
        velocity.push(format!(
            "damping: velocities decay at {} /s until t = {} s",
            d.rate, d.until
        ));
    }
    let mut integrate = match dfsph {
        None => std::mem::take(&mut velocity),
        Some(_) => {
            velocity.push("v* = v + dt a (non-pressure forces)".to_string());
            vec!["positions only (the velocity is advanced)".to_string()]
        }
    };
    if !axes.is_empty() {
        integrate.push(format!("positions wrap along {}", axes.join(", ")));
    }
    match scene.adaptive {
        Some(_) => integrate.push("symplectic Euler (dt from the clock)".to_string()),
        None => integrate.push(format!("symplectic Euler (dt = {} s)", scene.dt)),
    }
    StageProse {
        density,
        forces,
        velocity,
        integrate,
    }
}

/// The boundary's share of density, forces and integrate, in words.
pub(super) fn boundary_prose(scene: &Scene, boundary: &BoundaryInfo, prose: &mut StageProse) {
    let effects = &scene.effects;
    let dfsph = effects.pressure.dfsph();
    let StageProse {
        density,
        forces,
        integrate,
        ..
    } = prose;
    match effects.boundary {
        BoundaryMethod::Impulse(b) => {
            density.push(format!(
                "boundary impulse: pseudo wall particle (scale {:.3})",
                boundary.wall_density_scale
            ));
            integrate.push(format!(
                "boundary impulse: collision with restitution {}",
                b.restitution
            ));
        }
        BoundaryMethod::Particles(b) => {
            density.push(match b.sampling {
                crate::scene::BoundarySampling::Surface => format!(
                    "boundary particles: density of {} samples (Akinci volumes x {:.3})",
                    boundary.samples, boundary.volume_scale
                ),
                crate::scene::BoundarySampling::Lattice => format!(
                    "boundary particles: density of {} samples on the fluid lattice, one kernel radius deep (a fluid particle's mass x {:.3})",
                    boundary.samples, boundary.volume_scale
                ),
            });
            let solved = b.pressure == crate::scene::SamplePressure::Solved;
            forces.push(format!(
                "boundary particles: {}{}",
                match (dfsph.is_some(), solved) {
                    (true, true) => "no pressure force here (the DFSPH solves give each sample a stiffness of its own: dfsph_walls after dfsph_factor and after each dfsph_source, reading the fluid within h from the step's lists, rho_w = rho0 + sum_f m W - (its rest fluid share) held to rho0, relaxed by half)",
                    (true, false) => "no pressure force here (the DFSPH solves push against the samples with each particle's own pressure mirrored)",
                    _ => "pressure force",
                },
                match (b.friction > 0.0, dfsph.is_some()) {
                    (true, _) => format!(", friction {}", b.friction),
                    // The shader skips the walk that would only sum zeros.
                    (false, true) => "; without friction no sample is walked here".to_string(),
                    (false, false) => String::new(),
                }
            ));
            integrate.push(guard_description(
                scene,
                if solved {
                    "at the wall faces"
                } else {
                    "half a spacing inside the walls"
                },
            ));
        }
        BoundaryMethod::DummyParticles(d) => {
            density.push(format!(
                "boundary dummy_particles: density of {} wall particles on the fluid lattice, one kernel radius deep (a fluid particle's mass each)",
                boundary.samples
            ));
            forces.push(format!(
                "boundary dummy_particles: pressure force with each wall particle's pressure and density (monaghan form), contact repulsion within {} spacings{}",
                crate::sim::params::CONTACT_RADIUS,
                match (d.slip, effects.viscosity) {
                    (crate::scene::Slip::No, Some(_)) =>
                        ", viscosity against the extrapolated wall velocity (no slip)",
                    (crate::scene::Slip::No, None) => ", no slip (no viscosity to apply it)",
                    (crate::scene::Slip::Free, _) => ", free slip",
                }
            ));
            integrate.push(format!(
                "face contact: within {} spacings of a wall face, pushed off by ({} c)^2/2 (1 - d/d0)^2",
                crate::sim::params::FACE_CONTACT_RANGE,
                d.face_contact_speed
            ));
            integrate.push(guard_description(scene, "at the wall faces"));
        }
    }
}

pub(super) fn solve_description(solve: Solve, d: &crate::scene::DfsphParams) -> Vec<String> {
    let (what, residual, tolerance) = match solve {
        Solve::Divergence => (
            "divergence-free solve",
            "max(D rho/Dt, 0) dt / rho0",
            d.divergence_tolerance,
        ),
        Solve::Density => (
            "constant-density solve",
            "max(rho* - rho0, 0) / rho0",
            d.density_tolerance,
        ),
    };
    vec![format!(
            "{what}: {}Jacobi iterations of dfsph_source + dfsph_correct until the average {residual} <= {tolerance} ({} to {} iterations; convergence judged on the GPU by dfsph_check)",
            if d.warm_start {
                "warm start from the last step's pressure, then "
            } else {
                ""
            },
            d.min_iterations,
            d.max_iterations,
        )]
}

/// The gradient correction pass, in words.
pub(super) fn gradient_correction(c: &crate::scene::GradientCorrection) -> Vec<String> {
    vec![format!(
        "kernel gradient correction: {} (L_i = (sum V_j grad W_ij x (x_j - x_i))^-1 over fluid and boundary, identity where det < {}), applied to every pressure gradient",
        c.method(),
        c.min_determinant()
    )]
}

/// The DFSPH factor pass, in words.
pub(super) fn dfsph_factor(scene: &Scene) -> Vec<String> {
    vec![
        format!(
            "alpha_i = rho_i / (GF.GD + sum m^2 gF.gD) ({})",
            match scene.kernel {
                crate::scene::SmoothingKernel::Muller => {
                    "poly6 density gradient, spiky force gradient"
                }
                crate::scene::SmoothingKernel::Wendland => "Wendland C2 gradients",
            }
        ),
        if scene.effects.dfsph_solved_walls() {
            "the static boundary gradients, each wall particle's fluid neighbours and each particle's wall neighbours listed for the solves' iterations"
        } else {
            "the static boundary gradients kept for the solves' iterations"
        }
        .into(),
    ]
}

/// The surface normals pass, in words.
pub(super) fn surface_normals() -> Vec<String> {
    vec!["surface normals n = h sum m/rho grad W_poly6 (for surface tension)".into()]
}

/// The probes pass, in words.
pub(super) fn probes(probes: &crate::scene::Probes) -> Vec<String> {
    vec![format!(
        "{} probes ({}) sampled {}: Shepard-interpolated over the fluid at each point, the free surface along each gauge, the wall particles' pair forces on each obstacle",
        probes.probes.len(),
        probes.kinds().join(", "),
        match probes.interval {
            Some(t) => format!("every {t} s"),
            None => "every step".into(),
        }
    )]
}

/// The adaptive time step's pass, in words.
pub(super) fn time_step(scene: &Scene, a: &crate::scene::AdaptiveTimeStep) -> Vec<String> {
    vec![format!(
        "adaptive dt = min(cfl {} h / (c + v_max), {} sqrt(h / a_max), viscous limit, {} s), at least {} s, landing on each frame",
        a.cfl, a.force_factor, scene.dt, a.min_dt
    )]
}

/// What integrate adds with the grid search.
pub(super) fn next_cell_counts() -> String {
    "the next step's cell counts (so grid_count runs only in the first step of a submission)".into()
}

/// The equation of state density applies and the pressure force forces applies, in words.
fn pressure_prose(scene: &Scene) -> (String, String) {
    let pressure = &scene.effects.pressure;
    if pressure.dfsph().is_some() {
        return (
            "no equation of state (DFSPH solves for the pressure)".into(),
            "no pressure term (DFSPH: the non-pressure forces only)".into(),
        );
    }
    let rest_density = scene.material.rest_density;
    let equation_of_state = format!(
        "pressure: {} (k = {} Pa, c = {:.2} m/s{})",
        pressure.method(),
        pressure.stiffness(rest_density),
        pressure.speed_of_sound(rest_density),
        if pressure.clamp_negative() {
            ", negative pressure clamped"
        } else {
            ""
        }
    );
    let pressure_force = format!(
        "pressure force ({} form, {} gradient)",
        match pressure.force() {
            crate::scene::PressureForce::Harada => "harada",
            crate::scene::PressureForce::Monaghan => "monaghan",
        },
        match scene.kernel {
            crate::scene::SmoothingKernel::Muller => "spiky",
            crate::scene::SmoothingKernel::Wendland => "wendland",
        }
    );
    (equation_of_state, pressure_force)
}

/// The viscosity forces applies, in words.
fn viscosity_prose(scene: &Scene, viscosity: Viscosity) -> String {
    match viscosity {
        Viscosity::Muller(m) => format!("viscosity: muller (mu = {})", m.mu),
        Viscosity::Xsph(x) => format!("viscosity: xsph (epsilon = {})", x.epsilon),
        Viscosity::Artificial(a) => format!(
            "viscosity: artificial (alpha = {}, c = {} m/s)",
            a.alpha,
            a.speed_of_sound.unwrap_or_else(|| scene
                .effects
                .pressure
                .speed_of_sound(scene.material.rest_density))
        ),
    }
}

/// The moving solids' poses pass.
pub(super) fn solid_poses() -> Vec<String> {
    vec![format!(
        "each moving solid's pose at the step's time from its path, and {} ms before and after (its walls' velocity and acceleration)",
        crate::sim::moving::MOTION_DIFFERENCE_STEP * 1000.0
    )]
}
