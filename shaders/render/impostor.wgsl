// Sphere impostors: one camera-facing quad per particle, cut to a disc in the fragment shader,
// lit as a sphere and given the sphere's true depth so overlapping particles sort correctly.
// The colour map is the CPU twin in src/render/colormap.rs.

struct RenderParams {
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
    radius: f32,
    pressure_max: f32,
    speed_max: f32,
    // 0: the paper's pressure and speed; 1 pressure, 2 speed, 3 density over the range.
    colour_by: u32,
    range_low: f32,
    range_high: f32,
    // The surface style's scale of fluid depth (the tallest block's height), for absorption.
    surface_depth: f32,
    _pad1: f32,
}

@group(0) @binding(0) var<uniform> rp: RenderParams;

const DARK_BLUE: vec3<f32> = vec3<f32>(0.02, 0.07, 0.32);
const TURQUOISE: vec3<f32> = vec3<f32>(0.05, 0.62, 0.68);
const LIGHT_BLUE: vec3<f32> = vec3<f32>(0.45, 0.72, 0.96);
const NEAR_WHITE: vec3<f32> = vec3<f32>(0.93, 0.97, 1.0);
// Light direction in view space (up, left, towards the viewer).
const LIGHT: vec3<f32> = vec3<f32>(-0.4, 0.6, 0.7);

fn particle_colour(pressure: f32, speed: f32) -> vec3<f32> {
    let low_pressure = 1.0 - clamp(pressure / rp.pressure_max, 0.0, 1.0);
    let fast = clamp(speed / rp.speed_max, 0.0, 1.0);
    return DARK_BLUE * (1.0 - low_pressure) * (1.0 - fast)
        + TURQUOISE * low_pressure * (1.0 - fast)
        + LIGHT_BLUE * (1.0 - low_pressure) * fast
        + NEAR_WHITE * low_pressure * fast;
}

// One field's colour map, low to high: dark blue, turquoise, sand, red, linear between.
const FIELD_STOPS = array<vec3<f32>, 4>(
    vec3<f32>(0.02, 0.07, 0.32),
    vec3<f32>(0.05, 0.62, 0.68),
    vec3<f32>(0.93, 0.84, 0.38),
    vec3<f32>(0.78, 0.16, 0.10),
);

fn field_colour(value: f32) -> vec3<f32> {
    let x = 3.0 * clamp((value - rp.range_low) / (rp.range_high - rp.range_low), 0.0, 1.0);
    let k = min(u32(x), 2u);
    let stops = FIELD_STOPS;
    return mix(stops[k], stops[k + 1u], x - f32(k));
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) centre_view: vec3<f32>,
    @location(2) colour: vec3<f32>,
}

// A sphere's impostor: a camera-facing square around its centre, drawn as a four-vertex
// triangle strip per instance.
struct Impostor {
    clip: vec4<f32>,
    uv: vec2<f32>,
    centre_view: vec3<f32>,
}

fn impostor_corner(vertex: u32, position: vec3<f32>, flags: u32) -> Impostor {
    let uv = vec2<f32>(f32(vertex & 1u) * 2.0 - 1.0, f32(vertex >> 1u) * 2.0 - 1.0);
    let centre = (rp.view * vec4<f32>(position, 1.0)).xyz;
    var clip = rp.proj * vec4<f32>(centre + vec3<f32>(uv * rp.radius, 0.0), 1.0);
    // A removed particle (it left a domain without walls): every corner outside the view.
    if ((flags & PARTICLE_REMOVED) != 0u) {
        clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
    }
    return Impostor(clip, uv, centre);
}

@vertex
fn vs_main(
    @builtin(vertex_index) vertex: u32,
    @location(0) position: vec3<f32>,
    @location(1) velocity: vec3<f32>,
    @location(2) pressure: f32,
    @location(3) density: f32,
    @location(4) flags: u32,
) -> VertexOut {
    let corner = impostor_corner(vertex, position, flags);
    var out: VertexOut;
    out.clip = corner.clip;
    out.uv = corner.uv;
    out.centre_view = corner.centre_view;
    let speed = length(velocity);
    if (rp.colour_by == 1u) {
        out.colour = field_colour(pressure);
    } else if (rp.colour_by == 2u) {
        out.colour = field_colour(speed);
    } else if (rp.colour_by == 3u) {
        out.colour = field_colour(density);
    } else {
        out.colour = particle_colour(pressure, speed);
    }
    return out;
}

// What the surface style's untinted splats need of a sphere: its shape, not its colour.
struct ShapeOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) centre_view: vec3<f32>,
}

@vertex
fn vs_shape(
    @builtin(vertex_index) vertex: u32,
    @location(0) position: vec3<f32>,
    @location(4) flags: u32,
) -> ShapeOut {
    let corner = impostor_corner(vertex, position, flags);
    return ShapeOut(corner.clip, corner.uv, corner.centre_view);
}

struct FragmentOut {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_main(in: VertexOut) -> FragmentOut {
    let d2 = dot(in.uv, in.uv);
    if (d2 > 1.0) {
        discard;
    }
    let normal = vec3<f32>(in.uv, sqrt(1.0 - d2));
    let surface = in.centre_view + normal * rp.radius;
    let clip = rp.proj * vec4<f32>(surface, 1.0);
    let l = normalize(LIGHT);
    let diffuse = max(dot(normal, l), 0.0);
    let specular = pow(max(dot(reflect(-l, normal), vec3<f32>(0.0, 0.0, 1.0)), 0.0), 32.0);
    let lit = in.colour * (0.45 + 0.55 * diffuse) + vec3<f32>(0.25 * specular);
    var out: FragmentOut;
    out.colour = vec4<f32>(clamp(lit, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
    out.depth = clip.z / clip.w;
    return out;
}

// Obstacles and the tank: opaque faces, one triangle list with their normals, lit like the
// spheres and depth-tested against them. A face with a checker size (world metres) is the
// tank's floor or a wall, checkered so that motion over it reads; obstacles are plain.
const OBSTACLE: vec3<f32> = vec3<f32>(0.62, 0.58, 0.52);
const FLOOR_LIGHT: vec3<f32> = vec3<f32>(0.56, 0.56, 0.60);
const FLOOR_DARK: vec3<f32> = vec3<f32>(0.34, 0.34, 0.38);
// Walls stay dim, so the fluid in front of them reads.
const WALL_SHADE: f32 = 0.55;

struct BoxOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_view: vec3<f32>,
    @location(1) world: vec3<f32>,
    @location(2) @interpolate(flat) checker: f32,
    @location(3) @interpolate(flat) up: f32,
}

@vertex
fn vs_box(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) checker: f32,
) -> BoxOut {
    var out: BoxOut;
    out.clip = rp.proj * rp.view * vec4<f32>(position, 1.0);
    out.normal_view = (rp.view * vec4<f32>(normal, 0.0)).xyz;
    out.world = position;
    out.checker = checker;
    out.up = normal.y;
    return out;
}

@fragment
fn fs_box(in: BoxOut) -> @location(0) vec4<f32> {
    let diffuse = max(dot(normalize(in.normal_view), normalize(LIGHT)), 0.0);
    var base = OBSTACLE;
    if (in.checker > 0.0) {
        let cell = vec3<i32>(floor(in.world / in.checker + vec3<f32>(1e-3)));
        let light = ((cell.x + cell.y + cell.z) & 1) == 0;
        base = select(FLOOR_DARK, FLOOR_LIGHT, light);
        if (in.up < 0.5) {
            base *= WALL_SHADE;
        }
    }
    return vec4<f32>(base * (0.4 + 0.6 * diffuse), 1.0);
}

// See-through solids (a glass): drawn last, blended over the fluid and the scene. A face seen
// face-on hides `opacity` of what is behind it, one seen edge-on nearly all (Schlick's Fresnel
// term), so the outline reads however clear the solid is; highlights add their own cover.
const GLASS: vec3<f32> = vec3<f32>(0.84, 0.90, 0.95);

struct SeeThroughOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_view: vec3<f32>,
    @location(1) position_view: vec3<f32>,
    @location(2) @interpolate(flat) opacity: f32,
}

@vertex
fn vs_see_through(
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) checker: f32,
    @location(3) opacity: f32,
) -> SeeThroughOut {
    var out: SeeThroughOut;
    let view = rp.view * vec4<f32>(position, 1.0);
    out.clip = rp.proj * view;
    out.normal_view = (rp.view * vec4<f32>(normal, 0.0)).xyz;
    out.position_view = view.xyz;
    out.opacity = opacity;
    return out;
}

@fragment
fn fs_see_through(in: SeeThroughOut) -> @location(0) vec4<f32> {
    let to_eye = normalize(-in.position_view);
    var n = normalize(in.normal_view);
    // Both sides are drawn: light the side that faces the camera.
    if (dot(n, to_eye) < 0.0) {
        n = -n;
    }
    let facing = clamp(dot(n, to_eye), 0.0, 1.0);
    let fresnel = pow(1.0 - facing, 5.0);
    let light = normalize(LIGHT);
    let diffuse = max(dot(n, light), 0.0);
    let specular = pow(max(dot(reflect(-light, n), to_eye), 0.0), 48.0);
    let colour = GLASS * (0.55 + 0.45 * diffuse) + vec3<f32>(0.7 * specular);
    let cover = in.opacity + (1.0 - in.opacity) * fresnel + 0.6 * specular;
    return vec4<f32>(min(colour, vec3<f32>(1.0)), clamp(cover, 0.0, 1.0));
}
