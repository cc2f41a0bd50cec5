#import lib/scan
// Parallel exclusive prefix sum, step 1: each workgroup scans a block of BLOCK values in shared
// memory and writes the block's total for the next level. Each of its LANES threads loads and
// stores PER_LANE values a lane apart (coalesced), scans its own PER_LANE consecutive values
// serially, and the lanes' totals are scanned across the workgroup (Hillis-Steele): more values
// a level, so fewer levels and dispatches, for the same memory traffic.

@group(0) @binding(SLOT_SCAN_LEVEL) var<uniform> scan: ScanParams;
@group(0) @binding(SLOT_SCAN_VALUES) var<storage, read> values: array<u32>;
@group(0) @binding(SLOT_SCAN_PREFIX) var<storage, read_write> prefix: array<u32>;
@group(0) @binding(SLOT_SCAN_BLOCK_SUMS) var<storage, read_write> block_sums: array<u32>;

var<workgroup> block_values: array<u32, 1024>;

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wg: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = wg.x + wg.y * nwg.x;
    let start = block * BLOCK;
    for (var k = 0u; k < PER_LANE; k++) {
        let i = start + k * LANES + lane;
        var value = 0u;
        if (i < scan.len) {
            value = values[i];
        }
        block_values[k * LANES + lane] = value;
    }
    workgroupBarrier();
    // This lane's consecutive values, scanned in place (exclusive), their total kept.
    var running = 0u;
    for (var k = 0u; k < PER_LANE; k++) {
        let at = lane * PER_LANE + k;
        let value = block_values[at];
        block_values[at] = running;
        running = running + value;
    }
    let before = runs_before(lane, running);
    for (var k = 0u; k < PER_LANE; k++) {
        block_values[lane * PER_LANE + k] = block_values[lane * PER_LANE + k] + before;
    }
    workgroupBarrier();
    for (var k = 0u; k < PER_LANE; k++) {
        let i = start + k * LANES + lane;
        if (i < scan.len) {
            prefix[i] = block_values[k * LANES + lane];
        }
    }
    if (lane == LANES - 1u) {
        block_sums[block] = lane_totals[lane];
    }
}
