#import lib/solid_pose
#import periodic
// Composed into the boundary's walks when solids move (src/sim/moving.rs). Each moving
// group's samples were binned at rest in a grid of their own; the solid_poses pass has posed
// each group at the step's time (and half a difference step before and after). A walk looks
// a group up around the query point taken back into the rest frame (distances are the same
// there), and a sample's position is its rest position posed, so the samples never need
// sorting again.

const MOVING_SOLIDS: bool = true;

@group(0) @binding(SLOT_MOVING_CELL_START) var<storage, read> moving_start: array<u32>;
@group(0) @binding(SLOT_MOVING_CELL_COUNT) var<storage, read> moving_count: array<u32>;
// Three rows a solid: its pose now, MOTION_DIFFERENCE_STEP before, and as long after.
@group(0) @binding(SLOT_MOVING_POSES) var<storage, read> moving_poses: array<SolidPose>;

// Moving solid k's pose at the step's time.
fn pose_of(k: u32) -> SolidPose {
    return moving_poses[3u * k];
}

// The point of moving solid k's rest frame that stands at x now.
fn moving_rest_point(k: u32, x: vec3<f32>) -> vec3<f32> {
    let pose = pose_of(k);
    return pose.pivot + transpose(pose.rotation) * (x - pose.pivot - pose.offset);
}

// Whether the rest-frame point x lies within a kernel radius of moving solid k's samples;
// along a periodic axis (which no motion moves along) the samples may lie across the seam.
fn near_moving_solid(k: u32, x: vec3<f32>) -> bool {
    let s = moving_solids[k];
    let within = (x > s.rest_min.xyz - params.h) & (x < s.rest_max.xyz + params.h);
    return all(within | PERIODIC);
}

// The samples of a row of cells in moving solid k's rest grid.
fn moving_row(k: u32, row: RowCells) -> CellRange {
    let d = params.grid_dims;
    let base = k * d.x * d.y * d.z;
    return CellRange(moving_start[base + row.first], moving_start[base + row.last] + moving_count[base + row.last]);
}

// The moving solid sample b belongs to, or MAX_MOVING_SOLIDS for a static one (the static
// samples come first).
fn moving_solid_of(b: u32) -> u32 {
    if (b < moving_solids[0].first) {
        return MAX_MOVING_SOLIDS;
    }
    for (var k = 0u; k < min(moving_solid_count(), MAX_MOVING_SOLIDS); k++) {
        let s = moving_solids[k];
        if (b >= s.first && b < s.first + s.count) {
            return k;
        }
    }
    return MAX_MOVING_SOLIDS;
}

// Where sample b, at `rest` when still, stands now.
fn moved_sample_position(b: u32, rest: vec3<f32>) -> vec3<f32> {
    let k = moving_solid_of(b);
    if (k == MAX_MOVING_SOLIDS) {
        return rest;
    }
    return posed(pose_of(k), rest);
}

// Where sample b (at `rest` when still) stands now, and its velocity and acceleration by
// central differences of its path over 2 MOTION_DIFFERENCE_STEP; a static sample at rest.
struct SampleMotion {
    position: vec3<f32>,
    velocity: vec3<f32>,
    acceleration: vec3<f32>,
}

fn sample_motion(b: u32, rest: vec3<f32>) -> SampleMotion {
    let k = moving_solid_of(b);
    if (k == MAX_MOVING_SOLIDS) {
        return SampleMotion(rest, vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let e = MOTION_DIFFERENCE_STEP;
    let now = moving_poses[3u * k];
    let before = moving_poses[3u * k + 1u];
    let after = moving_poses[3u * k + 2u];
    let arm = rest - now.pivot;
    // Displacements from now, so that the differences keep their digits.
    let back = (before.offset - now.offset) + (before.rotation - now.rotation) * arm;
    let ahead = (after.offset - now.offset) + (after.rotation - now.rotation) * arm;
    return SampleMotion(posed(now, rest), (ahead - back) / (2.0 * e), (ahead + back) / (e * e));
}
