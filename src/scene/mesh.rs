//! Triangle meshes from OBJ (`tobj`) and STL (`stl_io`) files: read, placed in the scene by a
//! scale, a rotation and a translation, checked closed, and queried for the signed distance
//! to their surface (`parry3d`'s oriented triangle mesh, whose pseudo-normals tell inside from
//! outside).

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use glam::{DQuat, DVec3};
use parry3d_f64::query::PointQueryWithLocation;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

/// The triangles as read, vertices shared by position.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangleMesh {
    pub vertices: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// Where a mesh stands in the scene: scaled about its origin, then rotated, then moved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub scale: DVec3,
    pub rotation: DQuat,
    pub translation: DVec3,
}

impl Placement {
    pub fn apply(&self, p: DVec3) -> DVec3 {
        self.rotation * (self.scale * p) + self.translation
    }
}

/// Reads `path` by its extension (`.obj` or `.stl`, any case); the message says what failed.
pub fn read(path: &Path) -> Result<TriangleMesh, String> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mesh = match extension.as_deref() {
        Some("obj") => read_obj(path)?,
        Some("stl") => read_stl(path)?,
        _ => {
            return Err(format!(
                "{} is neither an OBJ (.obj) nor an STL (.stl) file",
                path.display()
            ))
        }
    };
    if mesh.triangles.is_empty() {
        return Err(format!("{} holds no triangle", path.display()));
    }
    Ok(mesh.merged())
}

fn read_obj(path: &Path) -> Result<TriangleMesh, String> {
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj(path, &options)
        .map_err(|e| format!("cannot read {} as OBJ: {e}", path.display()))?;
    let mut mesh = TriangleMesh {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for model in models {
        let base = mesh.vertices.len() as u32;
        let p = &model.mesh.positions;
        mesh.vertices.extend(
            p.chunks_exact(3)
                .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
        );
        let count = (p.len() / 3) as u32;
        for t in model.mesh.indices.chunks_exact(3) {
            if t.iter().any(|&i| i >= count) {
                return Err(format!(
                    "{}: a face refers to a vertex the file does not have",
                    path.display()
                ));
            }
            mesh.triangles.push([base + t[0], base + t[1], base + t[2]]);
        }
    }
    Ok(mesh)
}

fn read_stl(path: &Path) -> Result<TriangleMesh, String> {
    let mut file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let stl = stl_io::read_stl(&mut file)
        .map_err(|e| format!("cannot read {} as STL: {e}", path.display()))?;
    let vertices = stl
        .vertices
        .iter()
        .map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
        .collect();
    let triangles = stl
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| i as u32))
        .collect();
    Ok(TriangleMesh {
        vertices,
        triangles,
    })
}

impl TriangleMesh {
    /// The same surface with vertices at the same position shared, and triangles that lost an
    /// edge to the merge dropped.
    fn merged(&self) -> Self {
        let mut index: HashMap<[u64; 3], u32> = HashMap::new();
        let mut vertices = Vec::new();
        let remap: Vec<u32> = self
            .vertices
            .iter()
            .map(|v| {
                *index
                    .entry(v.to_array().map(f64::to_bits))
                    .or_insert_with(|| {
                        vertices.push(*v);
                        vertices.len() as u32 - 1
                    })
            })
            .collect();
        let triangles = self
            .triangles
            .iter()
            .map(|t| t.map(|i| remap[i as usize]))
            .filter(|[a, b, c]| a != b && b != c && a != c)
            .collect();
        Self {
            vertices,
            triangles,
        }
    }

    pub fn placed(&self, placement: &Placement) -> Self {
        Self {
            vertices: self.vertices.iter().map(|&v| placement.apply(v)).collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// Edges not shared by exactly two triangles: zero for a closed surface.
    pub fn open_edges(&self) -> usize {
        let mut uses: HashMap<(u32, u32), u32> = HashMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *uses.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
        uses.values().filter(|&&n| n != 2).count()
    }

    /// The enclosed volume, positive when the triangles wind counter-clockwise seen from
    /// outside (outward normals).
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.vertices.iter().fold(
            (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN)),
            |(lo, hi), &v| (lo.min(v), hi.max(v)),
        )
    }

    /// The closed surface as a distance query, its triangles turned outward if they wound
    /// the other way; an error where parry refuses the topology.
    pub fn closed_surface(&self) -> Result<ClosedSurface, String> {
        let flip = self.signed_volume() < 0.0;
        let vertices = self
            .vertices
            .iter()
            .map(|v| parry3d_f64::math::Vector::new(v.x, v.y, v.z))
            .collect();
        let triangles = self
            .triangles
            .iter()
            .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
            .collect();
        let flags = TriMeshFlags::ORIENTED | TriMeshFlags::HALF_EDGE_TOPOLOGY;
        let mesh = TriMesh::with_flags(vertices, triangles, flags).map_err(|e| {
            format!("is not a closed, consistently wound surface ({e}); check its normals")
        })?;
        Ok(ClosedSurface(Arc::new(mesh)))
    }
}

/// A closed surface's signed distance.
#[derive(Debug, Clone)]
pub struct ClosedSurface(Arc<TriMesh>);

impl ClosedSurface {
    /// Distance from `p` to the surface: negative inside, positive outside.
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        let point = parry3d_f64::math::Vector::new(p.x, p.y, p.z);
        let (projection, _) = self.0.project_local_point_and_get_location(point, false);
        let q = projection.point;
        let d = DVec3::new(q.x - p.x, q.y - p.y, q.z - p.z).length();
        if projection.is_inside {
            -d
        } else {
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube [0, 1]^3 as twelve outward triangles.
    fn cube() -> TriangleMesh {
        let vertices = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let triangles = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        TriangleMesh {
            vertices,
            triangles,
        }
    }

    #[test]
    fn the_cube_is_closed_with_unit_volume_and_signed_distances() {
        let cube = cube();
        assert_eq!(cube.open_edges(), 0);
        assert!((cube.signed_volume() - 1.0).abs() < 1e-12);
        let surface = cube.closed_surface().unwrap();
        assert!((surface.signed_distance(DVec3::splat(0.5)) + 0.5).abs() < 1e-12);
        assert!((surface.signed_distance(DVec3::new(0.5, 0.5, 1.25)) - 0.25).abs() < 1e-12);
        assert!((surface.signed_distance(DVec3::new(0.5, 0.1, 0.5)) + 0.1).abs() < 1e-12);
        // Turned inside out, it is read the same way.
        let mut flipped = cube.clone();
        flipped.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        let surface = flipped.closed_surface().unwrap();
        assert!(surface.signed_distance(DVec3::splat(0.5)) < 0.0);
    }

    #[test]
    fn a_cube_without_a_face_has_four_open_edges() {
        let mut open = cube();
        open.triangles.truncate(10);
        assert_eq!(open.open_edges(), 4);
    }
}
