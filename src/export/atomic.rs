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

/// Creates a temporary file beside `path` and registers it in one step under the registry's
/// lock, so an exit that removes unfinished files cannot miss it. The name is unpredictable and
/// the file is created exclusively (`O_EXCL`), so nothing planted in the folder, a link
/// least of all, is ever opened or written through.
fn create_tracked(path: &Path) -> std::io::Result<(File, PathBuf)> {
    use std::os::unix::fs::PermissionsExt;
    let mut open = UNFINISHED.lock().unwrap_or_else(|e| e.into_inner());
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // Modes as a plain create gives them (the umask applies), not tempfile's private 0600.
    let (file, temp) = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(PARTIAL_SUFFIX)
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(dir)?
        .keep()
        .map_err(|e| e.error)?;
    open.retain(|(p, _)| p != &temp);
    open.push((temp.clone(), false));
    Ok((file, temp))
}

/// How every temporary file's name ends.
pub const PARTIAL_SUFFIX: &str = ".partial";

/// Whether `name` is a temporary file of ours (a `.NAME.XXXXXX.partial`).
pub fn is_partial_file_name(name: &str) -> bool {
    name.starts_with('.') && name.ends_with(PARTIAL_SUFFIX)
}

/// Refuses to let a finished file replace what stands at `path` when that is a link, a folder
/// or a file nobody may write: the user put it there, and should hear of it.
pub fn check_replaceable(path: &Path) -> Result<()> {
    let refuse = |problem: &str| Error::Write {
        path: path.to_path_buf(),
        message: problem.to_string(),
    };
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io_error(path, e)),
        Ok(meta) if meta.file_type().is_symlink() => Err(refuse(
            "it is a symbolic link, and wgsph neither writes through a link nor replaces one; remove the link, or choose another --out",
        )),
        Ok(meta) if meta.is_dir() => Err(refuse(
            "a folder stands at that name; remove it, or choose another --out",
        )),
        Ok(meta) if meta.permissions().readonly() => Err(refuse(
            "the file there is write-protected, and wgsph does not replace a file you protected; make it writable (chmod u+w), remove it, or choose another --out",
        )),
        Ok(_) => Ok(()),
    }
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

/// A failed write of `path`: out of room (a full disk, a quota, a file-size limit, by the
/// `io::ErrorKind` anywhere among its causes) or any other failure.
pub(crate) fn io_error(path: &Path, e: impl std::error::Error + 'static) -> Error {
    use std::io::ErrorKind::{FileTooLarge, QuotaExceeded, StorageFull};
    let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(&e);
    let mut out_of_room = false;
    while let Some(c) = cause {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            out_of_room |= matches!(io.kind(), StorageFull | QuotaExceeded | FileTooLarge);
        }
        cause = c.source();
    }
    let (path, message) = (path.to_path_buf(), e.to_string());
    if out_of_room {
        Error::NoRoom { path, message }
    } else {
        Error::Write { path, message }
    }
}

impl AtomicFile {
    pub fn create(path: &Path) -> Result<Self> {
        check_replaceable(path)?;
        let (file, temp) = create_tracked(path).map_err(|e| io_error(path, e))?;
        Ok(Self {
            temp,
            path: path.to_path_buf(),
            writer: Some(BufWriter::new(file)),
            committed: false,
            keep_partial: false,
        })
    }

    /// Reopens the temporary file `partial` (a name in `path`'s folder, as a restart file
    /// recorded it) of an interrupted run's `path`, cut back to its first `len` bytes, to go on
    /// writing at its end; it is kept if dropped uncommitted. A link at that name is refused.
    pub fn resume(path: &Path, partial: &str, len: u64) -> Result<Self> {
        use std::io::{Seek, SeekFrom};
        use std::os::unix::fs::OpenOptionsExt;
        check_replaceable(path)?;
        if !is_partial_file_name(partial) || partial.contains('/') {
            return Err(Error::Write {
                path: path.to_path_buf(),
                message: format!("cannot resume it: the restart file names {partial:?} as its partial file, which is not one of wgsph's"),
            });
        }
        let temp = path.with_file_name(partial);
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
            .custom_flags(libc::O_NOFOLLOW)
            .open(&temp)
            .map_err(|e| missing(format!("cannot be opened ({e})")))?;
        let have = file.metadata().map_err(|e| io_error(path, e))?.len();
        if have < len {
            return Err(missing(format!("has only {have} bytes")));
        }
        file.set_len(len).map_err(|e| io_error(path, e))?;
        file.seek(SeekFrom::End(0)).map_err(|e| io_error(path, e))?;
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

    /// The temporary file's name in the folder, for a restart file to find it again.
    pub fn partial_name(&self) -> String {
        self.temp
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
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
        let file = writer.into_inner().map_err(|e| io_error(&self.path, e))?;
        file.sync_all().map_err(|e| io_error(&self.path, e))?;
        // Again at the end: something may have been put there while the file was written.
        check_replaceable(&self.path)?;
        std::fs::rename(&self.temp, &self.path).map_err(|e| io_error(&self.path, e))?;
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
    file.writer().flush().map_err(|e| io_error(path, e))?;
    file.commit()
}

/// Writes a whole text file atomically.
pub fn write_text(path: &Path, text: &str) -> Result<PathBuf> {
    write_atomically(path, |w| {
        w.write_all(text.as_bytes()).map_err(|e| io_error(path, e))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An encoder's error whose cause is an I/O error, as a GIF or PNG encoder reports one.
    #[derive(Debug)]
    struct Encoding(std::io::Error);

    impl std::fmt::Display for Encoding {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "encoding failed")
        }
    }

    impl std::error::Error for Encoding {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn a_write_out_of_room_is_told_by_its_kind_not_its_words() {
        let path = Path::new("out/x.png");
        let full = || std::io::Error::from(std::io::ErrorKind::StorageFull);
        assert!(matches!(io_error(path, full()), Error::NoRoom { .. }));
        assert!(matches!(
            io_error(path, Encoding(full())),
            Error::NoRoom { .. }
        ));
        // Words alone do not make it one: only the kind does.
        let worded = std::io::Error::other("No space left on device");
        assert!(matches!(io_error(path, worded), Error::Write { .. }));
        let denied = std::io::Error::from(std::io::ErrorKind::PermissionDenied);
        assert!(matches!(io_error(path, denied), Error::Write { .. }));
    }
}
