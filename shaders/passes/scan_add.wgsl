#import lib/scan
// Parallel exclusive prefix sum, step 2: add each block's scanned offset to its values (a
// workgroup of LANES threads per block of BLOCK values, as scan_blocks).

@group(0) @binding(SLOT_SCAN_LEVEL) var<uniform> scan: ScanParams;
@group(0) @binding(SLOT_SCAN_PREFIX) var<storage, read_write> prefix: array<u32>;
@group(0) @binding(SLOT_SCAN_BLOCK_OFFSETS) var<storage, read> block_offsets: array<u32>;

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wg: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = wg.x + wg.y * nwg.x;
    let offset = block_offsets[block];
    for (var k = 0u; k < PER_LANE; k++) {
        let i = block * BLOCK + k * LANES + lane;
        if (i < scan.len) {
            prefix[i] = prefix[i] + offset;
        }
    }
}
