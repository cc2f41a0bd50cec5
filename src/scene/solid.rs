//! `[[solid]]`: walls from a closed triangle mesh (OBJ or STL), as one module. The table and
//! its checks; the wall particles (the fluid's lattice continued into the solid down to the
//! kernel's reach, each as heavy as a fluid particle, as the dummy walls of the box are); the
//! lattice sites it takes from the fluid; and the signed-distance grid the GPU guard and face
//! contact read (`shaders/variants/solid_guard.wgsl`). The step reaches it through
//! `sim::registry` alone.

use std::path::PathBuf;

use glam::{DQuat, DVec3, Vec3};
use serde::Deserialize;

use super::mesh::{self, ClosedSurface, Placement};
use super::validator::Validator;
use super::{Aabb, BoundaryMethod, BoundarySampling, Effects, Scene};
use crate::error::Result;
use crate::sim::effect::{EffectBuffer, IntegrateHook, StepEffect};
use crate::sim::passes::slots::Slot;
use crate::sim::plan::kind::PassKind;

/// A `[[solid]]` table as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSolid {
    /// The mesh file, OBJ (`.obj`) or STL (`.stl`), relative to the scene file: a closed
    /// surface (every edge shared by two triangles).
    pub(super) mesh: String,
    /// Scales the mesh about its origin: one factor, or one per axis.
    #[serde(default)]
    #[schemars(with = "Option<serde_json::Value>")]
    pub(super) scale: Option<Scale>,
    /// Turns the scaled mesh about its origin: `[x, y, z]` Euler angles in degrees (about x,
    /// then y, then z), or `{ axis = [x, y, z], degrees = a }`.
    #[schemars(with = "Option<serde_json::Value>")]
    pub(super) rotate: Option<Rotation>,
    /// Moves the turned mesh, m.
    #[serde(default)]
    pub(super) translate: [f32; 3],
    /// The solid is everything outside the mesh: the mesh is the inner surface of a container
    /// that holds the fluid (a tank, a glass). Default false: the solid is the mesh's inside.
    #[serde(default)]
    pub(super) inverted: bool,
    /// A path the solid moves on (`[solid.motion]`); without, it stands still.
    pub(super) motion: Option<super::motion::RawMotion>,
    /// How much of what lies behind the solid its faces hide where seen face-on, from 0 (clear
    /// glass: its outline and edges still show) to 1 (opaque, the default). Drawing only.
    #[serde(default = "opaque")]
    pub(super) opacity: f32,
}

fn opaque() -> f32 {
    1.0
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub enum Scale {
    Uniform(f32),
    PerAxis([f32; 3]),
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub enum Rotation {
    /// Euler angles in degrees, applied about x, then y, then z.
    Euler([f32; 3]),
    AxisAngle {
        /// The axis, any length but zero.
        axis: [f32; 3],
        degrees: f32,
    },
}

/// A validated solid: where its mesh file is, where it stands, and its surface.
#[derive(Debug, Clone)]
pub struct Solid {
    pub mesh_file: PathBuf,
    pub placement: Placement,
    pub inverted: bool,
    /// The placed mesh's bounds.
    pub bounds: Aabb,
    /// Its path; None for a solid that stands still.
    pub motion: Option<super::motion::Motion>,
    /// Its placed triangles, as the outputs draw and export it.
    pub triangles: mesh::TriangleMesh,
    /// 1 opaque; below, drawn see-through (`opacity`).
    pub opacity: f32,
    surface: ClosedSurface,
}

impl PartialEq for Solid {
    fn eq(&self, other: &Self) -> bool {
        (
            &self.mesh_file,
            self.placement,
            self.inverted,
            &self.motion,
            self.opacity,
        ) == (
            &other.mesh_file,
            other.placement,
            other.inverted,
            &other.motion,
            other.opacity,
        )
    }
}

impl Solid {
    /// Distance from `p` to the solid's surface: positive on the fluid's side, negative in
    /// the solid.
    pub fn fluid_side_distance(&self, p: DVec3) -> f64 {
        let d = self.surface.signed_distance(p);
        if self.inverted {
            -d
        } else {
            d
        }
    }

    /// Its triangles' vertices where it stands at time `t` (as placed, for a still one).
    pub fn vertices_at(&self, t: f64) -> Vec<DVec3> {
        let vertices = &self.triangles.vertices;
        match &self.motion {
            Some(motion) => {
                let pose = motion.pose(t);
                vertices.iter().map(|&v| pose.apply(v)).collect()
            }
            None => vertices.clone(),
        }
    }

    /// `fluid_side_distance`, measured only within `cap` of the mesh's bounds; beyond them,
    /// `cap` on the fluid's side (outside the mesh) or `-cap` in the solid (outside an
    /// inverted one), without querying the mesh.
    pub fn distance_within(&self, p: DVec3, cap: f64) -> f64 {
        let near = self.bounds.min.as_dvec3() - cap;
        let far = self.bounds.max.as_dvec3() + cap;
        if p.cmpge(near).all() && p.cmple(far).all() {
            self.fluid_side_distance(p)
        } else if self.inverted {
            -cap
        } else {
            cap
        }
    }
}

/// The solids of a scene, each checked: its file read and closed, its placement valid, its
/// walls inside the domain, and a boundary that samples them.
pub(super) fn validate(
    v: &Validator,
    raw: &[RawSolid],
    domain: Aabb,
    effects: &Effects,
    kernel_radius: f32,
    adaptive: bool,
) -> Result<Vec<Solid>> {
    let lattice_walls = match effects.boundary {
        BoundaryMethod::DummyParticles(_) => true,
        BoundaryMethod::Particles(p) => p.sampling == BoundarySampling::Lattice,
        BoundaryMethod::Impulse(_) => false,
    };
    if !raw.is_empty() && !lattice_walls {
        return Err(v.invalid(
            "solid[0]",
            "needs walls made of lattice particles: [boundary] method = \"dummy_particles\", or method = \"particles\" with sampling = \"lattice\"",
        ));
    }
    let mut out = Vec::with_capacity(raw.len());
    for (i, solid) in raw.iter().enumerate() {
        let key = format!("solid[{i}]");
        let placement = placement(v, &key, solid.scale, solid.rotate, solid.translate)?;
        let (mesh_file, surface, bounds, triangles) =
            closed_mesh(v, &key, &solid.mesh, &placement, "a solid")?;
        // An inverted solid's walls lie outside its mesh, to the kernel's reach.
        let reach = if solid.inverted { kernel_radius } else { 0.0 };
        let needed = Aabb {
            min: bounds.min - reach,
            max: bounds.max + reach,
        };
        if !(domain.contains(needed.min) && domain.contains(needed.max)) {
            return Err(v.invalid(
                &key,
                format!(
                    "reaches outside the domain: its walls span {:?}..{:?}, the domain {:?}..{:?}{}",
                    needed.min,
                    needed.max,
                    domain.min,
                    domain.max,
                    if solid.inverted {
                        " (an inverted solid's walls lie one kernel radius outside its mesh: grow the domain by that much)"
                    } else {
                        ""
                    }
                ),
            ));
        }
        let motion = match &solid.motion {
            Some(raw) => Some(super::motion::validate_for_scene(
                v, &key, raw, effects, adaptive,
            )?),
            None => None,
        };
        if !(0.0..=1.0).contains(&solid.opacity) {
            return Err(v.invalid(
                &format!("{key}.opacity"),
                format!(
                    "must be from 0 (clear) to 1 (opaque), got {}",
                    solid.opacity
                ),
            ));
        }
        out.push(Solid {
            mesh_file,
            placement,
            inverted: solid.inverted,
            bounds,
            motion,
            triangles,
            opacity: solid.opacity,
            surface,
        });
    }
    let moving = out.iter().filter(|s| s.motion.is_some()).count();
    use crate::sim::moving::MAX_MOVING_SOLIDS;
    if moving > MAX_MOVING_SOLIDS {
        return Err(v.invalid(
            "solid",
            format!("moves {moving} solids; at most {MAX_MOVING_SOLIDS} may move"),
        ));
    }
    Ok(out)
}

/// The mesh file named at `{key}.mesh` (relative to the scene), read, placed and checked
/// closed, as `what` (for the message) needs it: its path, its surface, its bounds and its
/// placed triangles.
pub(super) fn closed_mesh(
    v: &Validator,
    key: &str,
    mesh: &str,
    placement: &Placement,
    what: &str,
) -> Result<(PathBuf, ClosedSurface, Aabb, mesh::TriangleMesh)> {
    let base = v.path.parent().unwrap_or(std::path::Path::new("."));
    let mesh_file = base.join(mesh);
    let mesh_key = format!("{key}.mesh");
    let read = mesh::read(&mesh_file).map_err(|e| v.invalid(&mesh_key, e))?;
    let placed = read.placed(placement);
    let open = placed.open_edges();
    if open > 0 {
        return Err(v.invalid(
            &mesh_key,
            format!(
                "{} is not closed: {open} of its edges are not shared by exactly two triangles; {what} must be a closed surface",
                mesh_file.display()
            ),
        ));
    }
    let surface = placed
        .closed_surface()
        .map_err(|e| v.invalid(&mesh_key, format!("{}: {e}", mesh_file.display())))?;
    let (lo, hi) = placed.bounds();
    let bounds = Aabb {
        min: lo.as_vec3(),
        max: hi.as_vec3(),
    };
    Ok((mesh_file, surface, bounds, placed))
}

/// Where a mesh stands: its `scale`, `rotate` and `translate` at `key`.
pub(super) fn placement(
    v: &Validator,
    key: &str,
    scale: Option<Scale>,
    rotate: Option<Rotation>,
    translate: [f32; 3],
) -> Result<Placement> {
    let scale = match scale {
        None => [1.0; 3],
        Some(Scale::Uniform(s)) => [s; 3],
        Some(Scale::PerAxis(s)) => s,
    };
    if !scale.iter().all(|c| c.is_finite() && *c > 0.0) {
        return Err(v.invalid(
            &format!("{key}.scale"),
            format!("must be a number or three numbers, each above 0, got {scale:?}"),
        ));
    }
    let scale = DVec3::from(scale.map(f64::from));
    let rotation = match rotate {
        None => DQuat::IDENTITY,
        Some(Rotation::Euler(angles)) => {
            let [x, y, z] = v.finite3(&format!("{key}.rotate"), angles)?.to_array();
            DQuat::from_euler(
                glam::EulerRot::ZYX,
                (z as f64).to_radians(),
                (y as f64).to_radians(),
                (x as f64).to_radians(),
            )
        }
        Some(Rotation::AxisAngle { axis, degrees }) => {
            let axis = v.finite3(&format!("{key}.rotate.axis"), axis)?.as_dvec3();
            if axis.length() == 0.0 || !degrees.is_finite() {
                return Err(v.invalid(
                    &format!("{key}.rotate"),
                    format!("needs a non-zero axis and a finite angle, got axis {axis:?}, degrees {degrees}"),
                ));
            }
            DQuat::from_axis_angle(axis.normalize(), (degrees as f64).to_radians())
        }
    };
    let translation = v.finite3(&format!("{key}.translate"), translate)?;
    Ok(Placement {
        scale,
        rotation,
        translation: translation.as_dvec3(),
    })
}

/// The fluid lattice's sites: the domain's lowest corner plus half a spacing, in steps of a
/// spacing, over `region` (grown by `reach`), clipped to the domain.
pub(super) fn lattice_sites(
    scene: &Scene,
    region: Aabb,
    reach: f64,
) -> impl Iterator<Item = DVec3> {
    let s = scene.spacing as f64;
    let origin = scene.domain.min.as_dvec3() + 0.5 * s;
    let lo = ((region.min.as_dvec3() - reach - origin) / s)
        .floor()
        .max(DVec3::ZERO);
    let top = (scene.domain.max.as_dvec3() - origin) / s;
    let hi = ((region.max.as_dvec3() + reach - origin) / s)
        .ceil()
        .min(top.floor());
    let [i0, j0, k0] = lo.to_array().map(|c| c as i64);
    let [i1, j1, k1] = hi.to_array().map(|c| c as i64);
    (k0..=k1).flat_map(move |k| {
        (j0..=j1).flat_map(move |j| {
            (i0..=i1).map(move |i| origin + DVec3::new(i as f64, j as f64, k as f64) * s)
        })
    })
}

/// Where the fluid's lattice gives way to a solid's walls: sites nearer the surface than
/// this (on the fluid's side) are the wall's. Half a spacing, where a lattice aligned with a
/// face has its first fluid layer; a surface that cuts the lattice at an angle then leaves no
/// gap between the fluid and its wall particles (the wall stands at most that much proud of
/// the mesh).
fn clearance(scene: &Scene) -> f64 {
    0.5 * scene.spacing as f64 * (1.0 - 1e-3)
}

/// Wall particle sites of every solid: the lattice sites inside it to the kernel radius and
/// those nearer its surface than the fluid's first layer (`clearance`), each with a fluid
/// particle's volume.
pub fn wall_sites(scene: &Scene) -> Vec<(DVec3, f64)> {
    let h = scene.kernel_radius as f64;
    let clearance = clearance(scene);
    let mut out = Vec::new();
    for solid in scene.solids.iter().filter(|s| s.motion.is_none()) {
        out.extend(sites_of(scene, solid, h, clearance).map(|p| (p, 1.0)));
    }
    out.sort_by(|a, b| a.0.to_array().partial_cmp(&b.0.to_array()).unwrap());
    out.dedup_by(|a, b| (a.0 - b.0).length() < 1e-9);
    out
}

/// One solid's wall particle sites at rest (`wall_sites`).
fn sites_of<'a>(
    scene: &'a Scene,
    solid: &'a Solid,
    h: f64,
    clearance: f64,
) -> impl Iterator<Item = DVec3> + 'a {
    let region = if solid.inverted {
        scene.domain
    } else {
        solid.bounds
    };
    lattice_sites(scene, region, h).filter(move |&p| {
        let d = solid.fluid_side_distance(p);
        d < clearance && d > -h && !scene.in_obstacle(p.as_vec3(), 0.0)
    })
}

/// Each moving solid's wall particle sites at rest, with its path.
pub fn moving_walls(scene: &Scene) -> Vec<crate::sim::effect::MovingWalls> {
    let h = scene.kernel_radius as f64;
    let clearance = clearance(scene);
    scene
        .solids
        .iter()
        .filter_map(|solid| {
            let motion = solid.motion.clone()?;
            Some(crate::sim::effect::MovingWalls {
                sites: sites_of(scene, solid, h, clearance).collect(),
                motion,
            })
        })
        .collect()
}

/// Whether a fluid particle at `p` would stand in a solid or among its wall particles
/// (`clearance`).
pub fn occupies(scene: &Scene, p: Vec3) -> bool {
    let clearance = clearance(scene);
    scene
        .solids
        .iter()
        .any(|solid| solid.distance_within(p.as_dvec3(), clearance) < clearance)
}

/// The signed-distance grid over the domain (two cells beyond it on every side), one value
/// a node half a spacing apart: the distance to the nearest solid's surface, positive on the
/// fluid's side, held to two kernel radii either way. Half a spacing, because interpolating
/// the distance across an inside edge (where it is the smaller of two) falls short: on these
/// nodes a resting lattice's sites are nodes, so the face contact leaves them be, as the
/// box's does.
pub struct DistanceGrid {
    pub origin: Vec3,
    pub cell: f32,
    pub dims: [u32; 3],
    pub values: Vec<f32>,
}

/// Nodes of the grid beyond the domain on each side.
const GRID_PADDING: f32 = 2.0;

impl DistanceGrid {
    fn shape(scene: &Scene) -> (Vec3, f32, [u32; 3]) {
        let cell = 0.5 * scene.spacing;
        let origin = scene.domain.min - GRID_PADDING * cell;
        let size = scene.domain.size() + 2.0 * GRID_PADDING * cell;
        let dims = (size / cell).ceil().as_uvec3() + 1;
        (origin, cell, dims.to_array())
    }

    pub fn new(scene: &Scene) -> Self {
        let (origin, cell, dims) = Self::shape(scene);
        let cap = 2.0 * scene.kernel_radius as f64;
        let mut values = Vec::with_capacity(dims.iter().product::<u32>() as usize);
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    let p = (origin + Vec3::new(i as f32, j as f32, k as f32) * cell).as_dvec3();
                    // A moving solid's walls move away from these nodes: it has no guard.
                    let d = scene
                        .solids
                        .iter()
                        .filter(|solid| solid.motion.is_none())
                        .fold(cap, |d, solid| d.min(solid.distance_within(p, cap)));
                    values.push(d.clamp(-cap, cap) as f32);
                }
            }
        }
        Self {
            origin,
            cell,
            dims,
            values,
        }
    }

    /// Bytes as WGSL's `SolidDistance`: origin and cell, dims, then the values x fastest.
    fn bytes_for(dims: [u32; 3]) -> u64 {
        32 + 4 * dims.iter().map(|&d| d as u64).product::<u64>()
    }

    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(Self::bytes_for(self.dims) as usize);
        out.extend(bytemuck::cast_slice(
            &self.origin.extend(self.cell).to_array(),
        ));
        out.extend(bytemuck::cast_slice(&[
            self.dims[0],
            self.dims[1],
            self.dims[2],
            0,
        ]));
        out.extend(bytemuck::cast_slice(&self.values));
        out
    }
}

/// The effect's registration: walls, the fluid it displaces, the guard grid and its shader.
pub struct MeshSolids;

impl StepEffect for MeshSolids {
    fn name(&self) -> &'static str {
        "solid"
    }

    fn wanted(&self, scene: &Scene) -> bool {
        scene.solids.iter().any(|s| s.motion.is_none())
    }

    fn integrate_hook(&self) -> Option<IntegrateHook> {
        Some(IntegrateHook {
            file: (
                "variants/solid_guard",
                include_str!("../../shaders/variants/solid_guard.wgsl"),
            ),
            acceleration: Some("solid_contact"),
            guard: Some("solid_guard"),
            ..IntegrateHook::default()
        })
    }

    fn wall_sites(&self, scene: &Scene) -> Vec<(DVec3, f64)> {
        wall_sites(scene)
    }

    fn plan_words(&self, scene: &Scene) -> Vec<(PassKind, String)> {
        let dims = DistanceGrid::shape(scene).2;
        vec![(
            PassKind::Integrate,
            format!(
                "{} mesh solid(s): face contact and guard (counted) from their signed distance on a {} x {} x {} grid, half a spacing apart",
                scene.solids.iter().filter(|s| s.motion.is_none()).count(),
                dims[0],
                dims[1],
                dims[2]
            ),
        )]
    }

    fn buffers(&self, scene: &Scene) -> Vec<(Slot, u64)> {
        vec![(
            Slot::SolidDistance,
            DistanceGrid::bytes_for(DistanceGrid::shape(scene).2),
        )]
    }

    fn contents(&self, scene: &Scene) -> Vec<EffectBuffer> {
        vec![EffectBuffer {
            slot: Slot::SolidDistance,
            contents: DistanceGrid::new(scene).to_bytes(),
        }]
    }
}

/// The registration of the solids that move: their wall particles, on their paths.
pub struct MovingMeshSolids;

impl StepEffect for MovingMeshSolids {
    fn name(&self) -> &'static str {
        "solid.motion"
    }

    fn wanted(&self, scene: &Scene) -> bool {
        scene.has_moving_solids()
    }

    fn moving_walls(&self, scene: &Scene) -> Vec<crate::sim::effect::MovingWalls> {
        moving_walls(scene)
    }

    fn plan_words(&self, scene: &Scene) -> Vec<(PassKind, String)> {
        let moving = scene.solids.iter().filter(|s| s.motion.is_some()).count();
        let words = format!(
            "{moving} moving solid(s): their wall particles posed on their paths at the clock's time, each looked up in its rest frame's grid"
        );
        vec![
            (PassKind::Density, words),
            (
                PassKind::WallPressure,
                "a moving wall's velocity and acceleration from its path (central differences)"
                    .into(),
            ),
        ]
    }
}
