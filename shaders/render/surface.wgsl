// Screen-space fluid surface (`[render] style = "surface"`), composed after impostor.wgsl (its
// RenderParams, sphere vertex stage and colour maps): the spheres' nearest depth and their
// summed thickness are splatted into two targets, the depth is smoothed by a separable
// bilateral filter that only mixes depths within a narrow range of the centre's (after Truong
// & Yuksel 2018, "A Narrow-Range Filter for Screen-Space Fluid Rendering"), normals come from
// the filtered depth, and each fluid pixel is shaded with a Fresnel reflection of a sky
// gradient, the scene behind refracted through it, and Beer-Lambert absorption by thickness.
// The full-screen passes run where the depth splat marked the stencil: the fluid's pixels.

// Depth targets hold the view distance of the nearest fluid; zero where there is none.
@group(1) @binding(0) var depth_in: texture_2d<f32>;
@group(1) @binding(1) var thickness_in: texture_2d<f32>;
@group(1) @binding(2) var scene_in: texture_2d<f32>;
@group(1) @binding(3) var<uniform> filter_params: FilterParams;

struct FilterParams {
    // The pass's direction in pixels: (1, 0) or (0, 1).
    direction: vec2<i32>,
    _pad0: u32,
    _pad1: u32,
}

struct DepthOut {
    @location(0) distance: f32,
    @builtin(frag_depth) depth: f32,
}

// The sphere's surface point in view space for a fragment of its impostor.
fn sphere_surface(in: ShapeOut) -> vec3<f32> {
    let d2 = dot(in.uv, in.uv);
    return in.centre_view + vec3<f32>(in.uv, sqrt(1.0 - d2)) * rp.radius;
}

@fragment
fn fs_depth(in: ShapeOut) -> DepthOut {
    if (dot(in.uv, in.uv) > 1.0) {
        discard;
    }
    let surface = sphere_surface(in);
    let clip = rp.proj * vec4<f32>(surface, 1.0);
    var out: DepthOut;
    out.distance = -surface.z;
    out.depth = clip.z / clip.w;
    return out;
}

// Thickness of the sphere along the view ray, summed over every sphere by additive blending.
@fragment
fn fs_thickness(in: ShapeOut) -> @location(0) vec4<f32> {
    let d2 = dot(in.uv, in.uv);
    if (d2 > 1.0) {
        discard;
    }
    return vec4<f32>(2.0 * rp.radius * sqrt(1.0 - d2), 0.0, 0.0, 0.0);
}

// Tinted (`[render] tint`): the thickness, and the sphere's colour_by colour weighted by it,
// so the shading finds the mean colour of the fluid along each ray.
@fragment
fn fs_thickness_tinted(in: VertexOut) -> @location(0) vec4<f32> {
    let d2 = dot(in.uv, in.uv);
    if (d2 > 1.0) {
        discard;
    }
    let t = 2.0 * rp.radius * sqrt(1.0 - d2);
    return vec4<f32>(t, t * in.colour);
}

struct FullscreenOut {
    @builtin(position) clip: vec4<f32>,
}

// One triangle covering the screen.
@vertex
fn vs_fullscreen(@builtin(vertex_index) vertex: u32) -> FullscreenOut {
    let x = f32(i32(vertex & 1u) * 4 - 1);
    let y = f32(i32(vertex >> 1u) * 4 - 1);
    var out: FullscreenOut;
    out.clip = vec4<f32>(x, y, 0.0, 1.0);
    return out;
}

fn load_depth(pixel: vec2<i32>) -> f32 {
    let size = vec2<i32>(textureDimensions(depth_in));
    return textureLoad(depth_in, clamp(pixel, vec2<i32>(0), size - vec2<i32>(1)), 0).r;
}

// The sphere radius in pixels at view distance z.
fn radius_in_pixels(z: f32) -> f32 {
    let height = f32(textureDimensions(depth_in).y);
    return rp.radius * rp.proj[1][1] * 0.5 * height / z;
}

@fragment
fn fs_filter(in: FullscreenOut) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(in.clip.xy);
    // The stencil runs this on the fluid's pixels only, so z0 > 0 (each pass keeps it so).
    let z0 = load_depth(pixel);
    let reach_pixels = clamp(3.0 * radius_in_pixels(z0), 1.0, 32.0);
    let reach = i32(reach_pixels);
    let sigma = max(0.5 * reach_pixels, 0.5);
    // The depth range that belongs to this surface: a sphere's diameter, plus what a surface
    // tilted up to about 56 degrees from the view climbs over the filter's reach. Depths
    // farther behind are another surface and are left out; nearer ones are clamped to the
    // range, so an edge in front does not pull the surface forward.
    let pixels_per_metre = radius_in_pixels(z0) / rp.radius;
    let range = 2.0 * rp.radius + 1.5 * reach_pixels / pixels_per_metre;
    var sum = 0.0;
    var weights = 0.0;
    for (var k = -reach; k <= reach; k++) {
        var z = load_depth(pixel + k * filter_params.direction);
        if (z <= 0.0 || z > z0 + range) {
            continue;
        }
        z = max(z, z0 - range);
        let spatial = exp(-f32(k * k) / (2.0 * sigma * sigma));
        let dz = (z - z0) / range;
        let w = spatial * exp(-0.5 * dz * dz);
        sum += w * z;
        weights += w;
    }
    return vec4<f32>(sum / weights, 0.0, 0.0, 0.0);
}

// The view-space point of a pixel at view distance z.
fn view_point(pixel: vec2<f32>, z: f32) -> vec3<f32> {
    let size = vec2<f32>(textureDimensions(depth_in));
    let ndc = vec2<f32>(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
    return vec3<f32>(ndc.x / rp.proj[0][0] * z, ndc.y / rp.proj[1][1] * z, -z);
}

// The surface normal (view space, toward the camera) from the filtered depth around a pixel:
// each axis takes the side whose depth step is smaller, so edges do not bend it.
fn surface_normal(pixel: vec2<i32>, centre: vec3<f32>, z: f32) -> vec3<f32> {
    var steps: array<vec3<f32>, 2>;
    for (var axis = 0; axis < 2; axis++) {
        var offset = vec2<i32>(0);
        offset[axis] = 1;
        let za = load_depth(pixel + offset);
        let zb = load_depth(pixel - offset);
        let pa = view_point(vec2<f32>(pixel + offset) + 0.5, za);
        let pb = view_point(vec2<f32>(pixel - offset) + 0.5, zb);
        let use_a = za > 0.0 && (zb <= 0.0 || abs(za - z) <= abs(zb - z));
        if (use_a) {
            steps[axis] = pa - centre;
        } else if (zb > 0.0) {
            steps[axis] = centre - pb;
        } else {
            var fallback = vec3<f32>(0.0);
            fallback[axis] = 1.0;
            steps[axis] = fallback;
        }
    }
    // x to the right, y down the image: their cross product faces the camera.
    var n = normalize(cross(steps[0], -steps[1]));
    if (n.z < 0.0) {
        n = -n;
    }
    return n;
}

const SKY_ZENITH: vec3<f32> = vec3<f32>(0.42, 0.62, 0.90);
const SKY_HORIZON: vec3<f32> = vec3<f32>(0.85, 0.90, 0.95);
const SKY_GROUND: vec3<f32> = vec3<f32>(0.32, 0.30, 0.28);
// The colour light scattered inside deep water takes on.
const DEEP_WATER: vec3<f32> = vec3<f32>(0.06, 0.32, 0.52);
// Absorption per fluid depth scale (red goes first, as in water).
const ABSORPTION: vec3<f32> = vec3<f32>(1.6, 0.55, 0.25);
// The tinted surface absorbs every channel alike, so the tint shows as given.
const TINTED_ABSORPTION: f32 = 1.2;

fn sky(direction: vec3<f32>) -> vec3<f32> {
    if (direction.y < 0.0) {
        return mix(SKY_HORIZON, SKY_GROUND, min(-4.0 * direction.y, 1.0));
    }
    return mix(SKY_HORIZON, SKY_ZENITH, sqrt(direction.y));
}

// Thickness varies slowly across the image: it is splatted at half the resolution.
fn load_thickness(pixel: vec2<i32>) -> vec4<f32> {
    return textureLoad(thickness_in, pixel / 2, 0);
}

@fragment
fn fs_shade(in: FullscreenOut) -> @location(0) vec4<f32> {
    let thickness = load_thickness(vec2<i32>(in.clip.xy)).r;
    return shade(in, thickness, DEEP_WATER, ABSORPTION);
}

// Tinted: the water takes the mean colour_by colour along the ray, absorbing evenly.
@fragment
fn fs_shade_tinted(in: FullscreenOut) -> @location(0) vec4<f32> {
    let t = load_thickness(vec2<i32>(in.clip.xy));
    let tint = t.gba / max(t.r, 1e-6);
    return shade(in, t.r, tint, vec3<f32>(TINTED_ABSORPTION));
}

fn shade(
    in: FullscreenOut,
    thickness: f32,
    water_colour: vec3<f32>,
    absorption: vec3<f32>,
) -> vec4<f32> {
    let pixel = vec2<i32>(in.clip.xy);
    // The stencil runs this on the fluid's pixels only (z > 0); the frame already holds the
    // scene behind everywhere else.
    let z = load_depth(pixel);
    let centre = view_point(in.clip.xy, z);
    let n = surface_normal(pixel, centre, z);
    let to_eye = normalize(-centre);
    let cosine = max(dot(n, to_eye), 0.0);
    let fresnel = 0.02 + 0.98 * pow(1.0 - cosine, 5.0);
    // The reflected ray in world space: the view matrix's rotation is orthonormal.
    let rotation = mat3x3<f32>(rp.view[0].xyz, rp.view[1].xyz, rp.view[2].xyz);
    let reflected = transpose(rotation) * reflect(-to_eye, n);
    let scale = max(rp.surface_depth, 1e-6);
    // What lies behind, seen through the surface: shifted along the normal by the thickness.
    let size = vec2<i32>(textureDimensions(scene_in));
    let shift = vec2<i32>(n.xy * vec2<f32>(1.0, -1.0) * 0.05 * f32(size.y) * min(thickness / scale, 1.0));
    let refracted = textureLoad(scene_in, clamp(pixel + shift, vec2<i32>(0), size - vec2<i32>(1)), 0).rgb;
    let transmitted = exp(-absorption * thickness / scale);
    let lit = 0.55 + 0.45 * max(dot(n, normalize(LIGHT)), 0.0);
    let water = refracted * transmitted + lit * water_colour * (vec3<f32>(1.0) - transmitted);
    let half_way = normalize(normalize(LIGHT) + to_eye);
    let specular = pow(max(dot(n, half_way), 0.0), 80.0);
    let colour = mix(water, sky(reflected), fresnel) + vec3<f32>(0.6 * specular);
    return vec4<f32>(clamp(colour, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}
