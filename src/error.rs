//! Every user-facing failure, with the file, the key and a hint at what would be valid.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// `reason` is not a `source`: the message already carries it, once.
    #[error("cannot read scene file {path}: {reason}")]
    SceneRead {
        path: PathBuf,
        reason: std::io::Error,
    },

    /// The TOML parser's message already names the key, line and column.
    #[error("{path}: {message}")]
    SceneParse { path: PathBuf, message: String },

    #[error("{path}: `{key}` {problem}")]
    SceneInvalid {
        path: PathBuf,
        key: String,
        problem: String,
    },

    #[error("invalid option {option}: {problem}")]
    InvalidOption { option: String, problem: String },

    #[error(
        "no GPU adapter found ({0}). On a machine without a GPU install Mesa's software Vulkan \
         driver: `apt-get install -y mesa-vulkan-drivers libvulkan1`"
    )]
    NoAdapter(String),

    #[error("the GPU device could not be created: {0}")]
    Device(String),

    #[error("the scene needs {needed} for {what}, but this adapter allows at most {allowed}")]
    TooLarge {
        what: String,
        needed: String,
        /// The limit with its unit, e.g. "134217728 bytes per storage buffer".
        allowed: String,
    },

    /// A scene whose buffers exceed the adapter's limits; `key` is what to change.
    #[error(
        "{path}: the scene needs {needed} for {what}, but this adapter allows at most {allowed}; `{key}` sets its size"
    )]
    SceneTooLarge {
        path: PathBuf,
        key: &'static str,
        what: String,
        needed: String,
        allowed: String,
    },

    #[error("GPU read-back failed: {0}")]
    Readback(String),

    /// An output folder refused: a link, another run's, or an unfinished run's.
    #[error("output folder {path}: {problem}")]
    OutputFolder { path: PathBuf, problem: String },

    #[error("output folder {path} cannot be used: {reason}")]
    OutputDir {
        path: PathBuf,
        reason: std::io::Error,
    },

    #[error(
        "{scene}: the simulation became unstable at frame {frame} (t = {time:.4} s): {problem}. \
         Likely cause: {cause}.{}",
        match last_good {
            Some(path) => format!(" The last good state is in {}", path.display()),
            None => String::new(),
        }
    )]
    Unstable {
        scene: PathBuf,
        frame: u32,
        time: f64,
        problem: String,
        cause: String,
        /// The VTK file holding the last good frame, once written.
        last_good: Option<PathBuf>,
    },

    /// A bug: the program broke one of its own rules.
    #[error("internal error: {0} (please report it)")]
    Internal(String),

    #[error("reading {path} failed: {message}")]
    Read { path: PathBuf, message: String },

    #[error("writing {path} failed: {message}")]
    Write { path: PathBuf, message: String },

    /// A write that ran out of room: a full disk, a quota or a file-size limit.
    #[error("writing {path} failed: {message}")]
    NoRoom { path: PathBuf, message: String },

    /// A restart file that cannot be resumed from: missing, damaged, or another run's.
    #[error("restart file {path}: {problem}")]
    Restart { path: PathBuf, problem: String },

    /// A frame given up part-way because the run was asked to stop (the simulation is back at
    /// the frame before it).
    #[error("the run was asked to stop during a frame")]
    FrameGivenUp,

    /// SIGINT or SIGTERM during a long frame: the frame was given up, the state is the last
    /// whole frame's, and the last restart file written (if any) is kept.
    #[error(
        "interrupted by {signal} during frame {frame}, which was given up (frames are kept whole); {}",
        match restart {
            Some((path, at)) => format!("the restart file {} holds frame {at}. Resume with: {resume}", path.display()),
            None => "no restart file was written yet, so the run starts again from frame 0".to_string(),
        }
    )]
    InterruptedDuringFrame {
        signal: &'static str,
        frame: u32,
        /// The restart file kept and the frame it holds.
        restart: Option<(PathBuf, u32)>,
        resume: String,
    },

    /// SIGINT or SIGTERM: the run stopped after a whole frame, its restart file written.
    #[error(
        "interrupted by {signal} after frame {frame}; the restart file {} holds it. Resume with: {resume}",
        restart.display()
    )]
    Interrupted {
        signal: &'static str,
        frame: u32,
        restart: PathBuf,
        resume: String,
    },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// A planned pass whose buffer the data does not hold: a bug, named for a report.
    pub(crate) fn missing_buffer(pass: &str, buffer: &str) -> Self {
        Error::Internal(format!(
            "the plan's {pass} pass needs the {buffer} buffers, which were not made"
        ))
    }
}
