use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Temporary files being written, each with whether a restart needs it kept.
static UNFINISHED: std::sync::Mutex<Vec<(PathBuf, bool)>> = std::sync::Mutex::new(Vec::new());

fn track(temp: &Path, keep: bool) {
    let mut open = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
    open.retain(|(p, _)| p != temp);
    open.push((temp.to_path_buf(), keep));
}

/// Creates a temporary file and registers it in one step under the registry's lock, so an
/// exit that removes unfinished files cannot miss it.
fn create_tracked(temp: &Path) -> std::io::Result<File> {
    let mut open = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
    let file = File::create(temp)?;
    open.retain(|(p, _)| p != temp);
    open.push((temp.to_path_buf(), false));
    Ok(file)
}

fn untrack(temp: &Path) {
    let mut open = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
    open.retain(|(p, _)| p != temp);
}

/// Removes every temporary file still being written, except those a restart file needs, and
/// exits with `status`: for a process that must stop at once leaving only complete files. The
/// registry stays locked until the exit, so no other thread starts a file meanwhile.
pub fn exit_removing_unfinished_files(status: i32) -> ! {
    let open = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
    for (temp, keep) in open.iter() {
        if !keep {
            let _ = std::fs::remove_file(temp);
        }
    }
    std::process::exit(status)
}

/// A file being written under a temporary name beside its final path; `commit` renames it into
/// place, and dropping it uncommitted removes the temporary file.
pub struct AtomicFile {
    temp: PathBuf,
    path: PathBuf,
    writer: Option<BufWriter<File>>,
    committed: bool,
    /// A file a restart may continue (the GIF): dropped uncommitted, its temporary file stays.
    keep_partial: bool,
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
        let file = create_tracked(&temp).map_err(|e| write_error(path, e))?;
        Ok(Self {
            temp,
            path: path.to_path_buf(),
            writer: Some(BufWriter::new(file)),
            committed: false,
            keep_partial: false,
        })
    }

    /// Reopens the temporary file of an interrupted run's `path`, cut back to its first `len`
    /// bytes (what a restart file recorded), to go on writing at its end; it is kept if
    /// dropped uncommitted.
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        use std::io::{Seek, SeekFrom};
        let temp = temp_path(path);
        let missing = |found: String| {
            Error::Write {
            path: path.to_path_buf(),
            message: format!(
                "cannot resume it: its partial file {} {found} (the restart file needs {len} bytes of it); run without --resume, or without this output",
                temp.display()
            ),
        }
        };
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(&temp)
            .map_err(|e| missing(format!("cannot be opened ({e})")))?;
        let have = file.metadata().map_err(|e| write_error(path, e))?.len();
        if have < len {
            return Err(missing(format!("has only {have} bytes")));
        }
        file.set_len(len).map_err(|e| write_error(path, e))?;
        file.seek(SeekFrom::End(0))
            .map_err(|e| write_error(path, e))?;
        track(&temp, true);
        Ok(Self {
            temp,
            path: path.to_path_buf(),
            writer: Some(BufWriter::new(file)),
            committed: false,
            keep_partial: true,
        })
    }

    /// Keeps the temporary file when dropped uncommitted, for a restart to continue.
    pub fn keep_partial(&mut self) {
        self.keep_partial = true;
        track(&self.temp, true);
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
        untrack(&self.temp);
        Ok(self.path.clone())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed && !self.keep_partial {
            self.writer.take();
            let _ = std::fs::remove_file(&self.temp);
        }
        if !self.committed {
            untrack(&self.temp);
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
