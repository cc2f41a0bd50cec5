#import lib/common
#import periodic
#import domain_walls
// Dummy-particle walls' face contact: a fluid particle closer than face_contact_range to a wall
// face is pushed off along the face's normal by the potential k/2 (1 - d/d0)^2, k =
// face_contact_stiffness. The contact between particles (wall_contact) is weakest midway
// between wall particles, where a lone splash at zero pressure could reach the face; this one
// is the same everywhere on the face. A resting lattice stands half a spacing off the faces,
// beyond its range, so it acts only on a particle driven at the wall.

// The acceleration on a particle at distance d from a face, along the face's unit normal n
// (pointing away from the wall).
fn face_push(d: f32, n: vec3<f32>) -> vec3<f32> {
    let d0 = params.face_contact_range;
    if (d0 <= 0.0 || d >= d0 || d <= 0.0) {
        return vec3<f32>(0.0);
    }
    return params.face_contact_stiffness / d0 * (1.0 - d / d0) * n;
}

// The acceleration from the box [lo, hi] on a particle outside it, by the distance to its
// nearest point (so edges and corners push along their diagonal).
fn box_contact(x: vec3<f32>, lo: vec3<f32>, hi: vec3<f32>) -> vec3<f32> {
    let r = x - clamp(x, lo, hi);
    let d = length(r);
    if (d <= 0.0) {
        return vec3<f32>(0.0);
    }
    return face_push(d, r / d);
}

// The acceleration from the domain's faces (not along periodic axes) on a particle inside it.
// Axis by axis: lavapipe runs the same sum written on boolean vectors far slower.
fn domain_face_contact(x: vec3<f32>) -> vec3<f32> {
    let d0 = params.face_contact_range;
    var push = vec3<f32>(0.0);
    if (d0 <= 0.0 || !DOMAIN_WALLS) {
        return push;
    }
    let k = params.face_contact_stiffness / d0;
    for (var axis = 0u; axis < 3u; axis++) {
        let below = max(x[axis] - params.domain_min[axis], 0.0);
        let above = max(params.domain_max[axis] - x[axis], 0.0);
        if (PERIODIC[axis]) {
            continue;
        }
        if (below < d0) {
            push[axis] += k * (1.0 - below / d0);
        }
        if (above < d0) {
            push[axis] -= k * (1.0 - above / d0);
        }
    }
    return push;
}
