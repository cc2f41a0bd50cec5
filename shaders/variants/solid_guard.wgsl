#import lib/face_contact
// Composed into integrate when the scene has [[solid]] meshes: their face contact and the
// guard behind their walls, both from the signed distance to the meshes' surfaces sampled on
// a grid (positive on the fluid's side). Like the box clamp, the guard puts a particle that got
// within wall_margin of a surface back at that distance and stops its motion into the solid;
// the wall particles do the real work. True when it moved the particle.

struct SolidDistance {
    // xyz: the grid's first node, w: the node spacing.
    origin: vec4<f32>,
    dims: vec4<u32>,
    values: array<f32>,
}

@group(0) @binding(SLOT_SOLID_DISTANCE) var<storage, read> solid_distance: SolidDistance;

fn solid_node(c: vec3<i32>) -> f32 {
    let d = vec3<i32>(solid_distance.dims.xyz);
    let q = clamp(c, vec3<i32>(0), d - vec3<i32>(1));
    return solid_distance.values[u32(q.x + d.x * (q.y + d.y * q.z))];
}

// The distance at x (w) and its gradient (xyz), by trilinear interpolation of the nodes.
fn solid_field(x: vec3<f32>) -> vec4<f32> {
    let g = (x - solid_distance.origin.xyz) / solid_distance.origin.w;
    let c = floor(g);
    let f = g - c;
    let i = vec3<i32>(c);
    let d000 = solid_node(i);
    let d100 = solid_node(i + vec3<i32>(1, 0, 0));
    let d010 = solid_node(i + vec3<i32>(0, 1, 0));
    let d110 = solid_node(i + vec3<i32>(1, 1, 0));
    let d001 = solid_node(i + vec3<i32>(0, 0, 1));
    let d101 = solid_node(i + vec3<i32>(1, 0, 1));
    let d011 = solid_node(i + vec3<i32>(0, 1, 1));
    let d111 = solid_node(i + vec3<i32>(1, 1, 1));
    // Along x on the four edges, then y, then z.
    let e00 = mix(d000, d100, f.x);
    let e10 = mix(d010, d110, f.x);
    let e01 = mix(d001, d101, f.x);
    let e11 = mix(d011, d111, f.x);
    let s0 = mix(e00, e10, f.y);
    let s1 = mix(e01, e11, f.y);
    let value = mix(s0, s1, f.z);
    let dx = mix(mix(d100 - d000, d110 - d010, f.y), mix(d101 - d001, d111 - d011, f.y), f.z);
    let dy = mix(e10 - e00, e11 - e01, f.z);
    let dz = s1 - s0;
    return vec4<f32>(vec3<f32>(dx, dy, dz) / solid_distance.origin.w, value);
}

// The face contact (face_push, lib/face_contact.wgsl) by the surfaces' distance; the field is
// not sampled where the walls have no face contact.
fn solid_contact(x: vec3<f32>) -> vec3<f32> {
    if (params.face_contact_range <= 0.0) {
        return vec3<f32>(0.0);
    }
    let field = solid_field(x);
    let slope = length(field.xyz);
    if (slope <= 0.0) {
        return vec3<f32>(0.0);
    }
    return face_push(field.w, field.xyz / slope);
}

fn solid_guard(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    let field = solid_field(*x);
    let slope = length(field.xyz);
    if (field.w >= params.wall_margin || slope <= 0.0) {
        return false;
    }
    let n = field.xyz / slope;
    *x += (params.wall_margin - field.w) * n;
    *v -= min(dot(*v, n), 0.0) * n;
    return true;
}
