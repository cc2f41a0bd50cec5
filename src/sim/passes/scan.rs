//! Counting sort step 2: a parallel exclusive prefix sum of the cell counts (replacing the
//! paper's single-thread scan, its named bottleneck). Each level scans blocks of `SCAN_BLOCK`
//! values in one workgroup each (256 threads, four values a thread); the block totals are
//! scanned by the next level and added back down. A grid of at most `SINGLE_SCAN_MAX` cells is
//! scanned by one workgroup in one dispatch (scan_single.wgsl) instead.

use crate::gpu::{Binding, Kernel};
use crate::sim::data::SimData;
use crate::sim::layout::{single_workgroup_scan, SCAN_BLOCK};
use crate::sim::passes::shaders;
use crate::sim::passes::slots::Slot;

pub struct Scan {
    /// One workgroup over the whole grid, when it is small enough: (kernel, bind group).
    single: Option<(Kernel, wgpu::BindGroup)>,
    blocks: Kernel,
    add: Kernel,
    /// Per level: (values scanned, bind group of the block scan, bind group of the add-back).
    levels: Vec<(u32, wgpu::BindGroup, Option<wgpu::BindGroup>)>,
}

impl Scan {
    pub fn new(device: &wgpu::Device, data: &SimData) -> Self {
        use Binding::*;
        let blocks = Kernel::with_bindings(
            device,
            "scan_blocks",
            &shaders::scan_blocks(),
            &[
                (Slot::ScanLevel, Uniform),
                (Slot::ScanValues, StorageRead),
                (Slot::ScanPrefix, StorageReadWrite),
                (Slot::ScanBlockSums, StorageReadWrite),
            ],
            &[],
        );
        let add = Kernel::with_bindings(
            device,
            "scan_add",
            &shaders::scan_add(),
            &[
                (Slot::ScanLevel, Uniform),
                (Slot::ScanPrefix, StorageReadWrite),
                (Slot::ScanBlockOffsets, StorageRead),
            ],
            &[],
        );
        let levels_data = &data.scan_levels;
        let single = match levels_data.as_slice() {
            [level] if single_workgroup_scan(level.len) => {
                let kernel = Kernel::with_bindings(
                    device,
                    "scan_single",
                    &shaders::scan_single(),
                    &[
                        (Slot::ScanLevel, Uniform),
                        (Slot::ScanValues, StorageRead),
                        (Slot::ScanPrefix, StorageReadWrite),
                    ],
                    &[],
                );
                let bind_group = kernel.bind(
                    device,
                    &[
                        (Slot::ScanLevel, &level.uniform),
                        (Slot::ScanValues, &data.cell_count),
                        (Slot::ScanPrefix, &data.cell_start),
                    ],
                );
                Some((kernel, bind_group))
            }
            _ => None,
        };
        let levels = levels_data
            .iter()
            .enumerate()
            .map(|(k, level)| {
                let (values, prefix) = if k == 0 {
                    (&data.cell_count, &data.cell_start)
                } else {
                    (&levels_data[k - 1].sums, &levels_data[k - 1].sums_prefix)
                };
                let scan_bg = blocks.bind(
                    device,
                    &[
                        (Slot::ScanLevel, &level.uniform),
                        (Slot::ScanValues, values),
                        (Slot::ScanPrefix, prefix),
                        (Slot::ScanBlockSums, &level.sums),
                    ],
                );
                // Levels below the top get their block offsets from the level above.
                let add_bg = (k + 1 < levels_data.len()).then(|| {
                    add.bind(
                        device,
                        &[
                            (Slot::ScanLevel, &level.uniform),
                            (Slot::ScanPrefix, prefix),
                            (Slot::ScanBlockOffsets, &level.sums_prefix),
                        ],
                    )
                });
                (level.len, scan_bg, add_bg)
            })
            .collect();
        Self {
            single,
            blocks,
            add,
            levels,
        }
    }

    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        if let Some((kernel, bind_group)) = &self.single {
            kernel.dispatch(encoder, bind_group, 1, 1);
            return;
        }
        for (len, bind_group, _) in &self.levels {
            self.blocks.dispatch(encoder, bind_group, *len, SCAN_BLOCK);
        }
        for (len, _, add_bg) in self.levels.iter().rev() {
            if let Some(add_bg) = add_bg {
                self.add.dispatch(encoder, add_bg, *len, SCAN_BLOCK);
            }
        }
    }
}
