use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A file being written under a temporary name beside its final path; `commit` renames it into
/// place, and dropping it uncommitted removes the temporary file.
pub struct AtomicFile {
    temp: PathBuf,
    path: PathBuf,
    writer: Option<BufWriter<File>>,
    committed: bool,
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

fn write_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

impl AtomicFile {
    pub fn create(path: &Path) -> Result<Self> {
        let temp = temp_path(path);
        let file = File::create(&temp).map_err(|e| write_error(path, e))?;
        Ok(Self {
            temp,
            path: path.to_path_buf(),
            writer: Some(BufWriter::new(file)),
            committed: false,
        })
    }

    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer.as_mut().expect("writer present until commit")
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Hands the stream to an encoder that owns it; give it back with `commit_with`.
    pub fn take_writer(&mut self) -> BufWriter<File> {
        self.writer.take().expect("writer taken once")
    }

    pub fn commit(mut self) -> Result<PathBuf> {
        let writer = self.writer.take().expect("writer present until commit");
        self.commit_with(writer)
    }

    /// Flushes `writer` (this file's stream) and renames the file into place.
    pub fn commit_with(mut self, writer: BufWriter<File>) -> Result<PathBuf> {
        let file = writer
            .into_inner()
            .map_err(|e| write_error(&self.path, e.error()))?;
        file.sync_all().map_err(|e| write_error(&self.path, e))?;
        std::fs::rename(&self.temp, &self.path).map_err(|e| write_error(&self.path, e))?;
        self.committed = true;
        Ok(self.path.clone())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed {
            self.writer.take();
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Writes a whole file through `write`, atomically.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
) -> Result<PathBuf> {
    let mut file = AtomicFile::create(path)?;
    write(file.writer())?;
    file.writer().flush().map_err(|e| write_error(path, e))?;
    file.commit()
}

pub(crate) fn io_error(path: &Path, e: impl std::fmt::Display) -> Error {
    write_error(path, e)
}

/// Writes a whole text file atomically.
pub fn write_text(path: &Path, text: &str) -> Result<PathBuf> {
    write_atomically(path, |w| {
        w.write_all(text.as_bytes())
            .map_err(|e| write_error(path, e))
    })
}
