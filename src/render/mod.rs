//! Off-screen rendering: a perspective camera, sphere impostors coloured by pressure and speed,
//! and read-back of the finished frame. No window and no surface.

pub mod camera;
pub mod colormap;
pub mod colour_bar;
mod impostors;
mod pipelines;
mod solid_faces;
pub mod surface;

pub use impostors::Renderer;

/// Checks the frame's targets and its read-back against the adapter's limits before anything
/// is allocated: the image side against the largest 2D texture, the read-back buffer (rows
/// padded to the copy alignment) against the largest buffer.
/// `source` names what set the size, for the error to name: `--size` or the scene's
/// `[camera] width and height`.
pub fn check_limits(
    limits: &wgpu::Limits,
    width: u32,
    height: u32,
    source: &str,
) -> crate::error::Result<()> {
    let side = limits.max_texture_dimension_2d;
    if width > side || height > side {
        return Err(crate::error::Error::TooLarge {
            what: format!("a {width}x{height} frame"),
            needed: format!("a texture {} texels on a side", width.max(height)),
            allowed: format!("{side} texels on a side; lower {source}"),
        });
    }
    let row = (width as u64 * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64);
    if row * height as u64 > limits.max_buffer_size {
        return Err(crate::error::Error::TooLarge {
            what: format!("the read-back of a {width}x{height} frame"),
            needed: format!("{} bytes", row * height as u64),
            allowed: format!(
                "{} bytes per buffer; lower {source}",
                limits.max_buffer_size
            ),
        });
    }
    Ok(())
}
