//! The solids' faces for the renderer: the opaque ones drawn with the obstacles and the tank,
//! and the see-through ones (`[[solid]] opacity` below 1) drawn last, over the fluid, blended
//! and depth-tested against everything drawn before them but not hiding it.

use crate::render::pipelines::FaceVertex;
use crate::scene::solid::Solid;

/// Every solid's triangles where it stands at time `t`, each vertex its position, its face's
/// normal, no checker and the solid's opacity: the opaque solids' first, then the see-through
/// ones'. A container (an inverted solid) keeps, as the tank does, only the walls whose
/// inside the camera at `eye` sees at rest (none between the camera and the fluid), lit from
/// inside; the choice is made at rest so a moving one keeps its count.
pub(super) fn solid_faces(solids: &[Solid], t: f64, eye: glam::Vec3) -> Vec<FaceVertex> {
    let mut opaque = Vec::new();
    let mut see_through = Vec::new();
    for solid in solids {
        let vertices = match solid.opacity < 1.0 {
            true => &mut see_through,
            false => &mut opaque,
        };
        let mesh = &solid.triangles;
        let posed = solid.vertices_at(t);
        // The fluid's side: outward, or inward for a container.
        let outward = if mesh.signed_volume() < 0.0 {
            -1.0
        } else {
            1.0
        };
        let facing = if solid.inverted { -outward } else { outward };
        let normal_at =
            |[a, b, c]: [glam::DVec3; 3]| (b - a).cross(c - a).normalize_or_zero() * facing;
        for triangle in &mesh.triangles {
            let rest = triangle.map(|i| mesh.vertices[i as usize]);
            if solid.inverted && normal_at(rest).dot(eye.as_dvec3() - rest[0]) <= 0.0 {
                continue;
            }
            let corners = triangle.map(|i| posed[i as usize]);
            let n = normal_at(corners).as_vec3();
            for p in corners.map(|p| p.as_vec3()) {
                vertices.push([p.x, p.y, p.z, n.x, n.y, n.z, 0.0, solid.opacity]);
            }
        }
    }
    opaque.extend(see_through);
    opaque
}

/// How many of `solid_faces`' vertices, at its end, are see-through.
pub(super) fn see_through_vertices(faces: &[FaceVertex]) -> u32 {
    faces.iter().rev().take_while(|v| v[7] < 1.0).count() as u32
}
