//! The one read-back helper: GPU buffer or texture -> host bytes, with the 256-byte row padding
//! of texture copies handled for any width.

use crate::error::{Error, Result};

/// A copy to the host, recorded into an encoder and not yet waited for: the read-back of one
/// frame can be in flight while the next frame's steps run.
pub struct PendingRead {
    staging: wgpu::Buffer,
    /// Texture reads: (tight, padded) row lengths in bytes.
    rows: Option<(usize, usize)>,
    /// The submission holding the copy, to wait for it alone (not for work submitted after).
    submission: Option<wgpu::SubmissionIndex>,
}

impl PendingRead {
    /// Records a copy of `size` bytes of `buffer` (which needs `COPY_SRC`) from `offset`.
    pub fn buffer(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        buffer: &wgpu::Buffer,
        offset: u64,
        size: u64,
    ) -> Self {
        let staging = staging(device, "readback", size);
        encoder.copy_buffer_to_buffer(buffer, offset, &staging, 0, size);
        Self {
            staging,
            rows: None,
            submission: None,
        }
    }

    /// Records a copy of an RGBA8 texture, rows padded to the copy alignment.
    pub fn texture(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
    ) -> Self {
        let (width, height) = (texture.width(), texture.height());
        let tight_row = width * 4;
        let padded_row = tight_row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let staging = staging(
            device,
            "texture readback",
            padded_row as u64 * height as u64,
        );
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        Self {
            staging,
            rows: Some((tight_row as usize, padded_row as usize)),
            submission: None,
        }
    }

    /// The copy went out in `submission`: waiting needs no later work to finish.
    pub fn submitted_in(mut self, submission: wgpu::SubmissionIndex) -> Self {
        self.submission = Some(submission);
        self
    }

    /// Waits until the copy (submitted since) is done and returns its bytes (texture rows
    /// tight).
    pub fn wait(self, device: &wgpu::Device) -> Result<Vec<u8>> {
        let bytes = map_and_copy(device, &self.staging, self.submission)?;
        Ok(match self.rows {
            Some((tight, padded)) => unpad_rows(&bytes, tight, padded),
            None => bytes,
        })
    }
}

fn staging(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// Copies `size` bytes of `buffer` (which needs `COPY_SRC`) from `offset` back to the host.
pub fn read_buffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Result<Vec<u8>> {
    let mut encoder = device.create_command_encoder(&Default::default());
    let read = PendingRead::buffer(device, &mut encoder, buffer, offset, size);
    queue.submit([encoder.finish()]);
    read.wait(device)
}

/// Reads a whole buffer as a vector of Pod values.
pub fn read_buffer_as<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
) -> Result<Vec<T>> {
    let bytes = read_buffer(device, queue, buffer, 0, buffer.size())?;
    Ok(bytemuck::pod_collect_to_vec(&bytes))
}

/// Reads an RGBA8 texture into tightly packed rows (width * 4 bytes each).
pub fn read_texture_rgba8(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<u8>> {
    let mut encoder = device.create_command_encoder(&Default::default());
    let read = PendingRead::texture(device, &mut encoder, texture);
    queue.submit([encoder.finish()]);
    read.wait(device)
}

/// Drops the padding at the end of each row.
pub(crate) fn unpad_rows(padded: &[u8], tight_row: usize, padded_row: usize) -> Vec<u8> {
    padded
        .chunks_exact(padded_row)
        .flat_map(|row| &row[..tight_row])
        .copied()
        .collect()
}

fn map_and_copy(
    device: &wgpu::Device,
    staging: &wgpu::Buffer,
    submission: Option<wgpu::SubmissionIndex>,
) -> Result<Vec<u8>> {
    let slice = staging.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = sender.send(r);
    });
    device
        .poll(wgpu::PollType::Wait {
            submission_index: submission,
            timeout: None,
        })
        .map_err(|e| Error::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| Error::Readback(e.to_string()))?
        .map_err(|e| Error::Readback(e.to_string()))?;
    let bytes = slice
        .get_mapped_range()
        .map_err(|e| Error::Readback(format!("{e:?}")))?
        .to_vec();
    staging.unmap();
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::unpad_rows;

    #[test]
    fn unpad_keeps_only_tight_rows() {
        let padded = [1, 2, 3, 0, 4, 5, 6, 0];
        assert_eq!(unpad_rows(&padded, 3, 4), vec![1, 2, 3, 4, 5, 6]);
    }
}
