#import lib/common
// Two maxima over a workgroup, by a tree in workgroup memory: `reduce_max2(lane, a, b)` returns
// the largest a and the largest b of the group in every lane. Used by the watchdog.

var<workgroup> reduce_a: array<f32, WORKGROUP_SIZE>;
var<workgroup> reduce_b: array<f32, WORKGROUP_SIZE>;

fn reduce_max2(lane: u32, a: f32, b: f32) -> vec2<f32> {
    reduce_a[lane] = a;
    reduce_b[lane] = b;
    workgroupBarrier();
    for (var stride = WORKGROUP_SIZE / 2u; stride > 0u; stride = stride / 2u) {
        if (lane < stride) {
            reduce_a[lane] = max(reduce_a[lane], reduce_a[lane + stride]);
            reduce_b[lane] = max(reduce_b[lane], reduce_b[lane + stride]);
        }
        workgroupBarrier();
    }
    return vec2<f32>(reduce_a[0], reduce_b[0]);
}
