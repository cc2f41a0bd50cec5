use std::path::{Path, PathBuf};

use image::ImageEncoder;

use crate::error::Result;
use crate::export::atomic::io_error;
use crate::export::write_atomically;

/// Writes tight RGB8 rows (as plotters draws them) as an opaque RGBA PNG.
pub fn write_rgb_png(path: &Path, rgb: &[u8], width: u32, height: u32) -> Result<PathBuf> {
    let rgba: Vec<u8> = rgb
        .chunks_exact(3)
        .flat_map(|c| [c[0], c[1], c[2], 255])
        .collect();
    write_png(path, &rgba, width, height)
}

/// Writes tight RGBA8 rows as a PNG.
pub fn write_png(path: &Path, rgba: &[u8], width: u32, height: u32) -> Result<PathBuf> {
    write_atomically(path, |w| {
        image::codecs::png::PngEncoder::new(w)
            .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
            .map_err(|e| io_error(path, e))
    })
}
