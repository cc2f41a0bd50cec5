use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::export::atomic::io_error;
use crate::export::AtomicFile;

/// The GIF's stream: the file, and a count of bytes still to drop. A resumed GIF's encoder
/// writes its header again; the file has it already.
struct GifStream {
    file: BufWriter<File>,
    skip: u64,
}

impl Write for GifStream {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.skip > 0 {
            let dropped = (self.skip as usize).min(buf.len());
            self.skip -= dropped as u64;
            return Ok(dropped);
        }
        self.file.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// A looping GIF written frame by frame; it appears under its name only when finished.
pub struct GifWriter {
    encoder: gif::Encoder<GifStream>,
    file_path: PathBuf,
    file: Option<AtomicFile>,
    width: u16,
    height: u16,
    delay_centiseconds: u16,
}

fn dimensions(path: &Path, width: u32, height: u32) -> Result<(u16, u16)> {
    Ok((
        u16::try_from(width).map_err(|_| too_wide(path, "wide"))?,
        u16::try_from(height).map_err(|_| too_wide(path, "high"))?,
    ))
}

/// An encoder on `stream` with the header written (a looping animation, no global palette).
fn encoder<W: Write>(path: &Path, stream: W, w: u16, h: u16) -> Result<gif::Encoder<W>> {
    let mut encoder = gif::Encoder::new(stream, w, h, &[]).map_err(|e| io_error(path, e))?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| io_error(path, e))?;
    Ok(encoder)
}

impl GifWriter {
    pub fn create(path: &Path, width: u32, height: u32, frame_rate: f32) -> Result<Self> {
        let atomic = AtomicFile::create(path)?;
        Self::on(path, atomic, width, height, frame_rate, 0)
    }

    /// Goes on with an interrupted run's GIF, cut back to the `bytes` its restart recorded.
    pub fn resume(
        path: &Path,
        width: u32,
        height: u32,
        frame_rate: f32,
        (bytes, partial): (u64, &str),
    ) -> Result<Self> {
        let (w, h) = dimensions(path, width, height)?;
        // The encoder writes its trailer when dropped: measure the header before.
        let header = encoder(path, Vec::new(), w, h)?.get_ref().len() as u64;
        let atomic = AtomicFile::resume(path, partial, bytes)?;
        Self::on(path, atomic, width, height, frame_rate, header)
    }

    fn on(
        path: &Path,
        mut atomic: AtomicFile,
        width: u32,
        height: u32,
        frame_rate: f32,
        skip: u64,
    ) -> Result<Self> {
        let (w, h) = dimensions(path, width, height)?;
        let stream = GifStream {
            file: atomic.take_writer(),
            skip,
        };
        Ok(Self {
            encoder: encoder(path, stream, w, h)?,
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

    /// Flushes what is written and returns the partial file's length, for a restart file; the
    /// partial file is kept from now on should the run stop unfinished.
    pub fn flushed_len(&mut self) -> Result<u64> {
        if let Some(file) = self.file.as_mut() {
            file.keep_partial();
        }
        let stream = self.encoder.get_mut();
        stream.flush().map_err(|e| io_error(&self.file_path, e))?;
        Ok(stream
            .file
            .get_ref()
            .metadata()
            .map_err(|e| io_error(&self.file_path, e))?
            .len())
    }

    /// The name of the GIF's temporary file, for a restart file.
    pub fn partial_name(&self) -> String {
        self.file
            .as_ref()
            .map(AtomicFile::partial_name)
            .unwrap_or_default()
    }

    pub fn finish(mut self) -> Result<PathBuf> {
        let stream = self
            .encoder
            .into_inner()
            .map_err(|e| io_error(&self.file_path, e))?;
        let file = self.file.take().expect("finish once");
        file.commit_with(stream.file)
    }
}

/// A GIF's sides are 16-bit.
fn too_wide(path: &Path, side: &str) -> crate::error::Error {
    crate::error::Error::Write {
        path: path.to_path_buf(),
        message: format!("GIF images are at most 65535 {side}"),
    }
}
