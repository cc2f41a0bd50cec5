use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::export::atomic::io_error;
use crate::export::AtomicFile;

/// A looping GIF written frame by frame; it appears under its name only when finished.
pub struct GifWriter {
    encoder: gif::Encoder<std::io::BufWriter<std::fs::File>>,
    file_path: PathBuf,
    file: Option<AtomicFile>,
    width: u16,
    height: u16,
    delay_centiseconds: u16,
}

impl GifWriter {
    pub fn create(path: &Path, width: u32, height: u32, frame_rate: f32) -> Result<Self> {
        let (w, h) = (
            u16::try_from(width)
                .map_err(|_| io_error(path, "GIF images are at most 65535 wide"))?,
            u16::try_from(height)
                .map_err(|_| io_error(path, "GIF images are at most 65535 high"))?,
        );
        let mut atomic = AtomicFile::create(path)?;
        let stream = atomic.take_writer();
        let mut encoder = gif::Encoder::new(stream, w, h, &[]).map_err(|e| io_error(path, e))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| io_error(path, e))?;
        Ok(Self {
            encoder,
            file_path: path.to_path_buf(),
            file: Some(atomic),
            width: w,
            height: h,
            delay_centiseconds: (100.0 / frame_rate).round().clamp(2.0, 65535.0) as u16,
        })
    }

    /// Appends one frame of tight RGBA8 rows (quantised to a 256-colour palette).
    pub fn add_frame(&mut self, rgba: &[u8]) -> Result<()> {
        let mut pixels = rgba.to_vec();
        let mut frame = gif::Frame::from_rgba_speed(self.width, self.height, &mut pixels, 10);
        frame.delay = self.delay_centiseconds;
        self.encoder
            .write_frame(&frame)
            .map_err(|e| io_error(&self.file_path, e))
    }

    pub fn finish(mut self) -> Result<PathBuf> {
        let stream = self
            .encoder
            .into_inner()
            .map_err(|e| io_error(&self.file_path, e))?;
        let file = self.file.take().expect("finish once");
        file.commit_with(stream)
    }
}
