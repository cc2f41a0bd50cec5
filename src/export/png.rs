use std::path::{Path, PathBuf};

use image::ImageEncoder;

use crate::error::Result;
use crate::export::atomic::io_error;
use crate::export::write_atomically;

/// Writes tight RGBA8 rows as a PNG.
pub fn write_png(path: &Path, rgba: &[u8], width: u32, height: u32) -> Result<PathBuf> {
    write_atomically(path, |w| {
        image::codecs::png::PngEncoder::new(w)
            .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
            .map_err(|e| io_error(path, e))
    })
}
