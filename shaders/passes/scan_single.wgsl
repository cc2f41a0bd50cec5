#import lib/scan
// Parallel exclusive prefix sum of a grid small enough for one workgroup (SINGLE_SCAN_MAX values
// at most): each of the LANES threads scans its own run of consecutive values serially in place,
// the runs' totals are scanned across the workgroup (Hillis-Steele), and each thread adds the
// runs before its own. One dispatch where the block scan needs a second level and an add-back:
// at small sizes the dispatches, not the values, are the cost.

@group(0) @binding(SLOT_SCAN_LEVEL) var<uniform> scan: ScanParams;
@group(0) @binding(SLOT_SCAN_VALUES) var<storage, read> values: array<u32>;
@group(0) @binding(SLOT_SCAN_PREFIX) var<storage, read_write> prefix: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(local_invocation_index) lane: u32) {
    let run = (scan.len + LANES - 1u) / LANES;
    let start = min(lane * run, scan.len);
    let end = min(start + run, scan.len);
    var running = 0u;
    for (var i = start; i < end; i++) {
        let value = values[i];
        prefix[i] = running;
        running = running + value;
    }
    let before = runs_before(lane, running);
    for (var i = start; i < end; i++) {
        prefix[i] = prefix[i] + before;
    }
}
