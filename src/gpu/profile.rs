//! GPU time per compute pass, grouped by the pass's label: while a profile is active on this
//! thread, every compute pass the simulation records writes a timestamp where it begins and
//! where it ends (`wgsph bench --profile`). With none active a pass records no timestamps, so
//! an ordinary run is recorded exactly as before. Every compute pass begins through
//! [`compute_pass`], the one place that knows whether to time it.

use std::cell::RefCell;

use crate::error::{Error, Result};
use crate::gpu::{read_buffer_as, GpuContext};

/// The GPU time of one label's passes, summed over the profile.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PassTime {
    /// Compute passes recorded under the label (an indirect dispatch the convergence check has
    /// emptied counts: it is recorded, and what it costs is timed).
    pub passes: u64,
    pub nanoseconds: f64,
}

/// What a finished profile measured, labels in the order their first pass was recorded.
#[derive(Debug, Clone, Default)]
pub struct PassProfile {
    pub labels: Vec<(&'static str, PassTime)>,
}

impl PassProfile {
    pub fn total_nanoseconds(&self) -> f64 {
        self.labels.iter().map(|(_, t)| t.nanoseconds).sum()
    }

    pub fn get(&self, label: &str) -> Option<PassTime> {
        self.labels
            .iter()
            .find(|(l, _)| *l == label)
            .map(|(_, t)| *t)
    }

    fn add(&mut self, label: &'static str, nanoseconds: f64) {
        match self.labels.iter_mut().find(|(l, _)| *l == label) {
            Some((_, time)) => {
                time.passes += 1;
                time.nanoseconds += nanoseconds;
            }
            None => self.labels.push((
                label,
                PassTime {
                    passes: 1,
                    nanoseconds,
                },
            )),
        }
    }
}

/// Query sets of this many timestamps, two per pass; more are made as a submission needs them.
const QUERIES_PER_SET: u32 = wgpu::QUERY_SET_MAX_QUERIES;

struct ActiveProfile {
    device: wgpu::Device,
    sets: Vec<wgpu::QuerySet>,
    /// The label of each pass recorded since the last flush, in recording order.
    pending: Vec<&'static str>,
    profile: PassProfile,
}

impl ActiveProfile {
    /// The query set and the index of the first of the two timestamps of the next pass.
    fn next_queries(&mut self) -> (wgpu::QuerySet, u32) {
        let first = 2 * self.pending.len() as u32;
        let set = (first / QUERIES_PER_SET) as usize;
        while self.sets.len() <= set {
            self.sets
                .push(self.device.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("profile timestamps"),
                    ty: wgpu::QueryType::Timestamp,
                    count: QUERIES_PER_SET,
                }));
        }
        (self.sets[set].clone(), first % QUERIES_PER_SET)
    }
}

thread_local! {
    static ACTIVE: RefCell<Option<ActiveProfile>> = const { RefCell::new(None) };
}

/// Starts timing every compute pass recorded on this thread from now on. An error when the
/// adapter cannot write timestamps.
pub fn start(ctx: &GpuContext) -> Result<()> {
    if !ctx
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY)
    {
        return Err(Error::Device(format!(
            "the adapter {} cannot write timestamps (wgpu's TIMESTAMP_QUERY), so passes cannot be \
             profiled",
            ctx.adapter_summary()
        )));
    }
    ACTIVE.with(|a| {
        *a.borrow_mut() = Some(ActiveProfile {
            device: ctx.device.clone(),
            sets: Vec::new(),
            pending: Vec::new(),
            profile: PassProfile::default(),
        })
    });
    Ok(())
}

/// Whether a profile is timing this thread's passes.
pub fn active() -> bool {
    ACTIVE.with(|a| a.borrow().is_some())
}

/// Begins a compute pass labelled `label`: timed when a profile is active.
pub fn compute_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &'static str,
) -> wgpu::ComputePass<'e> {
    let queries = ACTIVE.with(|a| {
        a.borrow_mut().as_mut().map(|active| {
            let queries = active.next_queries();
            active.pending.push(label);
            queries
        })
    });
    let timestamp_writes = queries
        .as_ref()
        .map(|(set, first)| wgpu::ComputePassTimestampWrites {
            query_set: set,
            beginning_of_pass_write_index: Some(*first),
            end_of_pass_write_index: Some(*first + 1),
        });
    encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
        label: Some(label),
        timestamp_writes,
    })
}

/// Reads the timestamps of every pass recorded since the last flush (all of them must have
/// been submitted) and adds each pass's time to its label. Waits for the GPU.
pub fn flush(ctx: &GpuContext) -> Result<()> {
    let Some((sets, pending)) = ACTIVE.with(|a| {
        a.borrow_mut()
            .as_mut()
            .map(|active| (active.sets.clone(), std::mem::take(&mut active.pending)))
    }) else {
        return Ok(());
    };
    if pending.is_empty() {
        return Ok(());
    }
    let queries = 2 * pending.len() as u32;
    let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("profile timestamps resolved"),
        size: queries as u64 * 8,
        usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    for (index, set) in sets.iter().enumerate() {
        let first = index as u32 * QUERIES_PER_SET;
        if first >= queries {
            break;
        }
        let count = (queries - first).min(QUERIES_PER_SET);
        encoder.resolve_query_set(set, 0..count, &resolve, first as u64 * 8);
    }
    ctx.queue.submit([encoder.finish()]);
    let ticks: Vec<u64> = read_buffer_as(&ctx.device, &ctx.queue, &resolve)?;
    let period_ns = ctx.queue.get_timestamp_period() as f64;
    ACTIVE.with(|a| {
        if let Some(active) = a.borrow_mut().as_mut() {
            for (pass, label) in pending.iter().enumerate() {
                let elapsed = ticks[2 * pass + 1].saturating_sub(ticks[2 * pass]);
                active.profile.add(label, elapsed as f64 * period_ns);
            }
        }
    });
    Ok(())
}

/// Flushes what is left and ends the profile; None when none was active.
pub fn finish(ctx: &GpuContext) -> Result<Option<PassProfile>> {
    flush(ctx)?;
    Ok(ACTIVE.with(|a| a.borrow_mut().take().map(|active| active.profile)))
}

/// One dispatch in its own compute pass.
pub fn in_pass(
    encoder: &mut wgpu::CommandEncoder,
    label: &'static str,
    record: impl FnOnce(&mut wgpu::ComputePass<'_>),
) {
    let mut pass = compute_pass(encoder, label);
    record(&mut pass);
}
