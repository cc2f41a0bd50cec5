//! Counting sort step 2: a parallel exclusive prefix sum of the cell counts (replacing the
//! paper's single-thread scan, its named bottleneck). Each level scans blocks of `SCAN_BLOCK`
//! values in one workgroup each (256 threads, four values a thread); the block totals are
//! scanned by the next level and added back down. A grid of at most `SINGLE_SCAN_MAX` cells is
//! scanned by one workgroup in one dispatch (scan_single.wgsl) instead.

use crate::error::Result;
use crate::gpu::{BoundKernel, Resource};
use crate::sim::data::SimData;
use crate::sim::layout::{single_workgroup_scan, SCAN_BLOCK};
use crate::sim::passes::slots::Slot;
use crate::sim::passes::{kernel_with, shaders};

pub struct Scan {
    /// One workgroup over the whole grid, when it is small enough.
    single: Option<BoundKernel>,
    /// Per level: (values scanned, its block scan, its add-back below the top level).
    levels: Vec<(u32, BoundKernel, Option<BoundKernel>)>,
}

/// One level's buffers: its uniform, the values it scans, their prefix, its block totals and
/// the block offsets added back (the scanned totals).
struct LevelBuffers<'a> {
    uniform: &'a wgpu::Buffer,
    values: &'a wgpu::Buffer,
    prefix: &'a wgpu::Buffer,
    sums: &'a wgpu::Buffer,
    offsets: &'a wgpu::Buffer,
}

impl LevelBuffers<'_> {
    fn resource(&self, slot: Slot) -> Option<Resource<'_>> {
        Some(Resource::Buffer(match slot {
            Slot::ScanLevel => self.uniform,
            Slot::ScanValues => self.values,
            Slot::ScanPrefix => self.prefix,
            Slot::ScanBlockSums => self.sums,
            Slot::ScanBlockOffsets => self.offsets,
            _ => return None,
        }))
    }
}

impl Scan {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Result<Self> {
        let levels_data = &data.scan_levels;
        let single = match levels_data.as_slice() {
            [level] if single_workgroup_scan(level.len) => {
                let buffers = LevelBuffers {
                    uniform: &level.uniform,
                    values: &data.cell_count,
                    prefix: &data.cell_start,
                    sums: &level.sums,
                    offsets: &level.sums_prefix,
                };
                let source = shaders::scan_single();
                Some(kernel_with(device, "scan_single", &source, &[], |slot| {
                    buffers.resource(slot)
                })?)
            }
            _ => None,
        };
        let (blocks, add) = (shaders::scan_blocks(), shaders::scan_add());
        let mut levels = Vec::with_capacity(levels_data.len());
        for (k, level) in levels_data.iter().enumerate() {
            let (values, prefix) = if k == 0 {
                (&data.cell_count, &data.cell_start)
            } else {
                (&levels_data[k - 1].sums, &levels_data[k - 1].sums_prefix)
            };
            let buffers = LevelBuffers {
                uniform: &level.uniform,
                values,
                prefix,
                sums: &level.sums,
                offsets: &level.sums_prefix,
            };
            let resources = |slot| buffers.resource(slot);
            let scan = kernel_with(device, "scan_blocks", &blocks, &[], resources)?;
            // Levels below the top get their block offsets from the level above.
            let add_back = (k + 1 < levels_data.len())
                .then(|| kernel_with(device, "scan_add", &add, &[], resources))
                .transpose()?;
            levels.push((level.len, scan, add_back));
        }
        Ok(Self { single, levels })
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        if let Some(single) = &self.single {
            single.kernel.dispatch(encoder, &single.bind_group, 1, 1);
            return;
        }
        for (len, scan, _) in &self.levels {
            scan.kernel
                .dispatch(encoder, &scan.bind_group, *len, SCAN_BLOCK);
        }
        for (len, _, add_back) in self.levels.iter().rev() {
            if let Some(add) = add_back {
                add.kernel
                    .dispatch(encoder, &add.bind_group, *len, SCAN_BLOCK);
            }
        }
    }
}
