#import slots
// Shared by the prefix sum's passes (scan_blocks, scan_add, scan_single): a level's length, the
// workgroup's shape, and the scan of the lanes' run totals across the workgroup.

struct ScanParams {
    len: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

const LANES: u32 = 256u;
// scan_blocks and scan_add: the values a lane takes, a block a workgroup.
const PER_LANE: u32 = 4u;
const BLOCK: u32 = LANES * PER_LANE;

var<workgroup> lane_totals: array<u32, 256>;

// Each lane's total of its own run in, the sum of the runs of the lanes before it out
// (Hillis-Steele over `lane_totals`, inclusive once done). Every lane of the workgroup calls it:
// it holds barriers.
fn runs_before(lane: u32, running: u32) -> u32 {
    lane_totals[lane] = running;
    workgroupBarrier();
    for (var offset = 1u; offset < LANES; offset = offset * 2u) {
        var left = 0u;
        if (lane >= offset) {
            left = lane_totals[lane - offset];
        }
        workgroupBarrier();
        lane_totals[lane] = lane_totals[lane] + left;
        workgroupBarrier();
    }
    return lane_totals[lane] - running;
}
