#import slots
#import particle_flags
// Shared by every SPH pass: the particle and parameter structs (mirrored by #[repr(C)] structs in
// src/sim/params.rs), Müller's viscosity kernel and the uniform grid helpers. The smoothing
// kernels are in kernels.wgsl, composed into the neighbour passes.

const WORKGROUP_SIZE: u32 = 64u;

struct Particle {
    position: vec3<f32>,
    id: u32,
    velocity: vec3<f32>,
    density: f32,
    pressure: f32,
    // DFSPH: the pressure each solve applied in the last step (sum of its kappa), carried with
    // the particle through the sort to warm-start the next step's solves. Zero otherwise.
    kappa_density: f32,
    kappa_divergence: f32,
    // PARTICLE_REMOVED once the particle has left a domain without walls.
    flags: u32,
}

// A particle that left a domain without walls (flag PARTICLE_REMOVED, `Particle::REMOVED`):
// parked far below the domain's low corner along each axis that is not periodic, each at its
// own spot two kernel radii from the next, so that no walk finds it a neighbour (not even
// another parked one), and drawn and written nowhere.
const PARKING_DISTANCE: f32 = 1.0e4;

fn parking_offset(id: u32) -> f32 {
    return PARKING_DISTANCE + 2.0 * params.h * f32(id);
}

fn is_removed(p: Particle) -> bool {
    return (p.flags & PARTICLE_REMOVED) != 0u;
}

struct SimParams {
    domain_min: vec3<f32>,
    particle_count: u32,
    domain_max: vec3<f32>,
    cell_size: f32,
    grid_dims: vec3<u32>,
    cell_count: u32,
    gravity: vec3<f32>,
    dt: f32,
    h: f32,
    h2: f32,
    mass: f32,
    rest_density: f32,
    stiffness: f32,
    viscosity_strength: f32,
    restitution: f32,
    wall_density_scale: f32,
    density_kernel_coef: f32,
    gradient_kernel_coef: f32,
    visc_laplacian_coef: f32,
    wall_margin: f32,
    clamp_negative_pressure: u32,
    speed_of_sound: f32,
    boundary_friction: f32,
    eos_speed_of_sound: f32,
    cfl: f32,
    force_factor: f32,
    viscous_dt_limit: f32,
    min_dt: f32,
    surface_tension: f32,
    damping_rate: f32,
    // Grid cells per kernel radius (1 or 2): the neighbour search reaches this many cells out.
    cell_reach: u32,
    // [gradient_correction]: below this det(M_i) a particle keeps the plain gradient.
    correction_min_determinant: f32,
    // The domain's length along each periodic axis (0 along the others).
    period: vec3<f32>,
    // Dummy-particle walls: fluid and wall particles closer than this repel on contact.
    contact_radius: f32,
    // Dummy-particle walls: the reach of the wall faces' contact (0 for other boundaries) and
    // its stiffness (lib/face_contact.wgsl).
    face_contact_range: f32,
    face_contact_stiffness: f32,
}

// A dummy wall particle's state, extrapolated from the fluid each step (wall_pressure.wgsl;
// src/sim/params.rs `WallState`).
struct WallState {
    velocity: vec3<f32>,
    pressure: f32,
    density: f32,
    // The fluid's share of the density a resting lattice filling the domain gives this wall
    // particle (static, set when the walls are sampled).
    rest_fluid_density: f32,
    _pad0: f32,
    _pad1: f32,
}

// The clock of an adaptive run (src/sim/params.rs `Clock`).
struct Clock {
    time: f32,
    dt: f32,
    frame_end: f32,
    steps: u32,
    dt_min: f32,
    dt_max: f32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(SLOT_PARAMS) var<uniform> params: SimParams;

// Thread index of a 1-D dispatch that may have been folded into two dimensions.
fn linear_index(gid: vec3<u32>, num_workgroups: vec3<u32>) -> u32 {
    return gid.x + gid.y * num_workgroups.x * WORKGROUP_SIZE;
}

// Laplacian of W_viscosity (the paper's eq. 11).
fn visc_laplacian(r: f32) -> f32 {
    return params.visc_laplacian_coef * (params.h - r);
}

// Grid cell of a position. Positions outside the grid (or non-finite) are clamped into the
// nearest edge cell, so a particle is never lost by the sort.
fn cell_coord(p: vec3<f32>) -> vec3<i32> {
    let c = vec3<i32>(floor((p - params.domain_min) / params.cell_size));
    return clamp(c, vec3<i32>(0), vec3<i32>(params.grid_dims) - vec3<i32>(1));
}

fn cell_index(c: vec3<i32>) -> u32 {
    let d = params.grid_dims;
    return u32(c.x) + d.x * (u32(c.y) + d.y * u32(c.z));
}

fn hash_u32(x: u32) -> u32 {
    var v = x;
    v ^= v >> 16u;
    v *= 0x7feb352du;
    v ^= v >> 15u;
    v *= 0x846ca68bu;
    v ^= v >> 16u;
    return v;
}

// Unit direction from particle b to particle a when the two coincide: a fixed pseudo-random
// direction per pair, antisymmetric in (a, b), so coincident particles separate instead of
// producing 0/0.
fn coincident_direction(a: u32, b: u32) -> vec3<f32> {
    let lo = min(a, b);
    let hi = max(a, b);
    let hsh = hash_u32(lo * 0x9e3779b9u ^ hash_u32(hi));
    let u = f32(hsh & 0xffffu) / 65535.0;
    let v = f32(hsh >> 16u) / 65535.0;
    let z = 2.0 * u - 1.0;
    let phi = 6.2831853 * v;
    let s = sqrt(max(0.0, 1.0 - z * z));
    let dir = vec3<f32>(s * cos(phi), s * sin(phi), z);
    return select(-dir, dir, a < b);
}

