//! Boundary particles (Akinci et al. 2012): the domain's walls sampled with one layer of static
//! particles, each with its own volume, sorted once into the simulation's grid.
//!
//! Akinci's per-sample "mass" is psi_b = rho0 V_b with V_b = 1 / sum_k W(x_b - x_k) over the
//! boundary samples k: where samples crowd (edges, corners) each counts for less. One flat layer
//! at the wall over-counts what the missing half-space of fluid would give a wall layer, so psi
//! carries a factor (default: calibrated on a flat wall, like the pseudo wall particle).

use glam::{DVec3, Vec3};

use crate::scene::{Aabb, BoundaryMethod, Scene};
use crate::sim::params::{poly6_coef, Grid};

/// Boundary samples ready for the GPU: sorted by cell, with per-cell start and count.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundarySamples {
    /// xyz: position, w: psi_b (kg, an effective mass).
    pub samples: Vec<[f32; 4]>,
    pub cell_start: Vec<u32>,
    pub cell_count: Vec<u32>,
    /// The factor applied to Akinci's psi.
    pub volume_scale: f32,
}

fn w_poly6(r2: f64, h: f64) -> f64 {
    if r2 >= h * h {
        0.0
    } else {
        poly6_coef(h) * (h * h - r2).powi(3)
    }
}

/// Samples on the six faces of `b` at `spacing`, offset by half a spacing like the fluid
/// lattice, each face extended by `extend` beyond its edges.
fn sample_box_faces(b: &Aabb, spacing: f64, extend: f64, out: &mut Vec<DVec3>) {
    let min = b.min.as_dvec3();
    let max = b.max.as_dvec3();
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let coords = |a: usize| {
            let (lo, hi) = (min[a] - extend, max[a] + extend);
            let start = min[a] + 0.5 * spacing
                - ((min[a] + 0.5 * spacing - lo) / spacing).floor() * spacing;
            let mut c = Vec::new();
            let mut x = start;
            while x <= hi + 1e-9 {
                c.push(x);
                x += spacing;
            }
            c
        };
        let (us, vs) = (coords(u), coords(v));
        for plane in [min[axis], max[axis]] {
            for &cu in &us {
                for &cv in &vs {
                    let mut p = DVec3::ZERO;
                    p[axis] = plane;
                    p[u] = cu;
                    p[v] = cv;
                    out.push(p);
                }
            }
        }
    }
}

/// All boundary sample positions of a scene: the domain walls, extended by one kernel radius
/// so edges and corners are covered, and the obstacle boxes' faces.
pub fn sample_positions(scene: &Scene) -> Vec<DVec3> {
    let s = scene.spacing as f64;
    let h = scene.kernel_radius as f64;
    let mut out = Vec::new();
    sample_box_faces(&scene.domain, s, h, &mut out);
    for obstacle in &scene.obstacles {
        sample_box_faces(obstacle, s, 0.0, &mut out);
    }
    // Faces meeting at an edge share the samples on it: keep one of each.
    out.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
    out.dedup_by(|a, b| (*a - *b).length() < 1e-6 * s);
    out
}

/// The factor on Akinci's psi that gives a lattice layer half a spacing from a flat wall of
/// samples the density the missing half-space of fluid would have given it.
pub fn calibrated_volume_scale(spacing: f64, h: f64) -> f64 {
    let reach = (h / spacing).ceil() as i64 + 1;
    // What the half-space beyond the wall would contribute, relative to the full lattice.
    let mut full = 0.0;
    let mut missing = 0.0;
    for k in -reach..=reach {
        for j in -reach..=reach {
            for i in -reach..=reach {
                let w = w_poly6(((i * i + j * j + k * k) as f64) * spacing * spacing, h);
                full += w;
                if i <= -1 {
                    missing += w;
                }
            }
        }
    }
    // Akinci's contribution of an infinite flat layer of samples (in the plane x = 0, on the
    // half-spacing lattice), seen from x = spacing / 2, with each sample's delta in the plane.
    let mut delta = 0.0;
    let mut seen = 0.0;
    for k in -reach..=reach {
        for j in -reach..=reach {
            let t2 = ((j * j + k * k) as f64) * spacing * spacing;
            delta += w_poly6(t2, h);
            seen += w_poly6(t2 + 0.25 * spacing * spacing, h);
        }
    }
    (missing / full) / (seen / delta)
}

/// Boundary samples with psi, sorted by the simulation grid's cells (binned in f32 like the
/// shaders), or None when the scene's boundary is not made of particles.
pub fn boundary_samples(scene: &Scene, grid: Grid) -> Option<BoundarySamples> {
    let BoundaryMethod::Particles(params) = scene.effects.boundary else {
        return None;
    };
    let h = scene.kernel_radius as f64;
    let rho0 = scene.material.rest_density as f64;
    let positions = sample_positions(scene);
    let scale = params
        .volume_scale
        .map(|v| v as f64)
        .unwrap_or_else(|| calibrated_volume_scale(scene.spacing as f64, h));

    // delta_b = sum_k W(x_b - x_k), with a hash on h-sized cells.
    let key = |p: DVec3| (p / h).floor().as_ivec3();
    let mut cells: std::collections::HashMap<glam::IVec3, Vec<usize>> = Default::default();
    for (i, p) in positions.iter().enumerate() {
        cells.entry(key(*p)).or_default().push(i);
    }
    let psi: Vec<f64> = positions
        .iter()
        .map(|&p| {
            let c = key(p);
            let mut delta = 0.0;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if let Some(list) = cells.get(&(c + glam::IVec3::new(dx, dy, dz))) {
                            for &k in list {
                                delta += w_poly6((p - positions[k]).length_squared(), h);
                            }
                        }
                    }
                }
            }
            scale * rho0 / delta
        })
        .collect();

    let cell_of = |p: Vec3| -> u32 {
        let mut c = [0u32; 3];
        for (axis, item) in c.iter_mut().enumerate() {
            let f = ((p[axis] - scene.domain.min[axis]) / grid.cell_size(scene)).floor();
            *item = (f as i64).clamp(0, grid.dims[axis] as i64 - 1) as u32;
        }
        c[0] + grid.dims[0] * (c[1] + grid.dims[1] * c[2])
    };
    let cell_total = grid.cell_count() as usize;
    let mut order: Vec<(u32, usize)> = positions
        .iter()
        .enumerate()
        .map(|(i, p)| (cell_of(p.as_vec3()), i))
        .collect();
    order.sort();
    let mut cell_count = vec![0u32; cell_total];
    for &(c, _) in &order {
        cell_count[c as usize] += 1;
    }
    let mut cell_start = vec![0u32; cell_total];
    let mut running = 0;
    for (start, &count) in cell_start.iter_mut().zip(&cell_count) {
        *start = running;
        running += count;
    }
    let samples = order
        .iter()
        .map(|&(_, i)| {
            let p = positions[i].as_vec3();
            [p.x, p.y, p.z, psi[i] as f32]
        })
        .collect();
    Some(BoundarySamples {
        samples,
        cell_start,
        cell_count,
        volume_scale: scale as f32,
    })
}

/// Whether a point lies inside an obstacle or closer than `margin` to one.
pub fn in_obstacle(scene: &Scene, p: Vec3, margin: f32) -> bool {
    scene
        .obstacles
        .iter()
        .any(|b| p.cmpgt(b.min - margin).all() && p.cmplt(b.max + margin).all())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calibration_is_a_fraction_of_akincis_volume() {
        // One flat layer over-counts: the factor is below one.
        let scale = calibrated_volume_scale(1.0, 2.0);
        assert!(scale > 0.1 && scale < 1.0, "{scale}");
    }
}
