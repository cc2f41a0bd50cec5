//! Moving solids' paths checked at load: over the scene's duration no moving solid may carry
//! its walls out of the domain, move along a periodic axis (its wall particles would have to
//! wrap across the seam) or pass through another solid. Each solid's vertices are posed
//! at times through the run and tested against every other solid's surface (and the other's
//! vertices against it), so a crossing is found where a vertex goes inside; an edge crossing an
//! edge with no vertex inside is not.

use std::borrow::Cow;

use glam::DVec3;

use super::motion::Pose;
use super::solid::Solid;
use super::validator::Validator;
use super::{Aabb, Scene};
use crate::error::{Error, Result};

/// The vertex positions tested over a run, at most: the times are spread so that a scene's
/// check stays well under a second.
const VERTEX_TESTS: usize = 2_000_000;

/// How many times through the run are tested, at least and at most.
const TIMES: (usize, usize) = (200, 4000);

/// Where the point `p` of the posed solid stands with the solid at rest.
fn at_rest(pose: &Pose, p: DVec3) -> DVec3 {
    pose.pivot + pose.rotation.inverse() * (p - pose.pivot - pose.offset)
}

fn pose_of(solid: &Solid, t: f64) -> Option<Pose> {
    solid.motion.as_ref().map(|m| m.pose(t))
}

/// How deep the posed point `p` lies inside `solid` at time t (posed by `pose`), m; zero or
/// less on the fluid's side.
fn depth_inside(solid: &Solid, pose: Option<&Pose>, p: DVec3, cap: f64) -> f64 {
    let rest = pose.map_or(p, |pose| at_rest(pose, p));
    -solid.distance_within(rest, cap)
}

/// Checks `solids`' paths over `duration` s on a lattice of `spacing` with `kernel_radius`: a
/// vertex may touch another solid to half a spacing deep, and an inverted solid's walls lie a
/// kernel radius outside its mesh.
pub(super) fn check(
    v: &Validator,
    solids: &[Solid],
    (domain, periodic): (Aabb, [bool; 3]),
    duration: f64,
    (spacing, kernel_radius): (f32, f32),
) -> Result<()> {
    if solids.iter().all(|s| s.motion.is_none()) {
        return Ok(());
    }
    let (tolerance, reach) = (0.5 * spacing as f64, kernel_radius as f64);
    let vertices: usize = solids.iter().map(|s| s.triangles.vertices.len()).sum();
    let times = (VERTEX_TESTS / vertices.max(1)).clamp(TIMES.0, TIMES.1);
    let (lo, hi) = (domain.min.as_dvec3(), domain.max.as_dvec3());
    for step in 0..=times {
        let t = duration * step as f64 / times as f64;
        let poses: Vec<Option<Pose>> = solids.iter().map(|s| pose_of(s, t)).collect();
        // A still solid's vertices stand where they were placed: borrowed, not copied.
        let posed: Vec<Cow<[DVec3]>> = solids
            .iter()
            .zip(&poses)
            .map(|(s, pose)| match pose {
                Some(pose) => Cow::Owned(
                    s.triangles
                        .vertices
                        .iter()
                        .map(|&v| pose.apply(v))
                        .collect(),
                ),
                None => Cow::Borrowed(&s.triangles.vertices[..]),
            })
            .collect();
        for (i, solid) in solids.iter().enumerate() {
            if solid.motion.is_none() {
                continue;
            }
            let margin = if solid.inverted { reach } else { 0.0 };
            if let Some(p) = posed[i]
                .iter()
                .find(|p| p.cmplt(lo + margin).any() || p.cmpgt(hi - margin).any())
            {
                return Err(v.invalid(
                    &format!("solid[{i}].motion"),
                    format!(
                        "carries the solid's walls out of the domain at t = {t:.3} s (a vertex at {:.4?}, the domain {:?}..{:?}): change the path, the placement or the domain",
                        p.to_array(),
                        domain.min,
                        domain.max
                    ),
                ));
            }
            along_periodic_axis(v, i, solid, &posed[i], (domain, periodic), t)?;
            for (j, other) in solids.iter().enumerate() {
                if j == i || (other.motion.is_some() && j < i) {
                    continue;
                }
                let cap = 2.0 * tolerance;
                let into_other = posed[i]
                    .iter()
                    .map(|&p| depth_inside(other, poses[j].as_ref(), p, cap))
                    .fold(0.0, f64::max);
                let into_this = posed[j]
                    .iter()
                    .map(|&p| depth_inside(solid, poses[i].as_ref(), p, cap))
                    .fold(0.0, f64::max);
                let depth = into_other.max(into_this);
                if depth > tolerance {
                    return Err(v.invalid(
                        &format!("solid[{i}].motion"),
                        format!(
                            "passes through solid[{j}] at t = {t:.3} s (a vertex {} inside it): change the path or the placement so that the solids stay apart",
                            if depth >= cap {
                                format!("at least {:.1} mm", 1e3 * cap)
                            } else {
                                format!("{:.1} mm", 1e3 * depth)
                            }
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Refuses a pose that moves any vertex of `solid` (`solid[i]`) along a periodic axis: a
/// piston along x or a turn about z keeps every z, as a domain periodic along z needs.
fn along_periodic_axis(
    v: &Validator,
    i: usize,
    solid: &Solid,
    posed: &[DVec3],
    (domain, periodic): (Aabb, [bool; 3]),
    t: f64,
) -> Result<()> {
    const AXES: [&str; 3] = ["x", "y", "z"];
    for axis in (0..3).filter(|&a| periodic[a]) {
        let tolerance = 1e-6 * domain.size()[axis] as f64;
        let moved = solid
            .triangles
            .vertices
            .iter()
            .zip(posed)
            .map(|(rest, now)| (now[axis] - rest[axis]).abs())
            .fold(0.0, f64::max);
        if moved > tolerance {
            return Err(v.invalid(
                &format!("solid[{i}].motion"),
                format!(
                    "moves the solid along the periodic axis {} ({:.2} mm at t = {t:.3} s): in a domain periodic along {0} a moving solid keeps every vertex's {0} (a translation across it, a turn about it)",
                    AXES[axis],
                    1e3 * moved
                ),
            ));
        }
    }
    Ok(())
}

/// The paths of `scene`'s moving solids checked over `duration` s, the `frames` that
/// `--frames` asks for, longer than the scene's own duration it was checked over at load.
pub(super) fn check_longer_run(scene: &Scene, duration: f64, frames: u32) -> Result<()> {
    let v = Validator {
        path: &scene.source,
        text: "",
        schema: super::reference::schema(),
    };
    check(
        &v,
        &scene.solids,
        (scene.domain, scene.periodic),
        duration,
        (scene.spacing, scene.kernel_radius),
    )
    .map_err(|e| match e {
        Error::SceneInvalid { path, key, problem } => Error::SceneInvalid {
            path,
            key,
            problem: format!(
                "{problem} (over the {duration:.3} s that --frames {frames} runs, past the scene's duration)"
            ),
        },
        other => other,
    })
}
