//! The output writer: a thread that encodes and writes each captured frame (PNG, the GIF's
//! palette and compression, VTK, PLY, surface meshes) and the restart files, in frame order,
//! while the stepping thread goes on. Its queue is bounded (`FRAMES_IN_FLIGHT`), so memory
//! stays at a few frames whatever the run's length; the files are those the stepping thread
//! would write itself.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::run::capture::CapturedFrame;
use crate::run::restart::{Fingerprints, Restart, SinkState};
use crate::run::OutputSinks;
use crate::sim::probes::ProbeRow;

/// Captured frames queued for the writer beyond the one it is writing.
pub const FRAMES_IN_FLIGHT: usize = 2;

/// What a restart file holds besides the frame's state and the sinks' own.
pub struct RestartLog {
    pub fingerprints: Fingerprints,
    pub elapsed_s: f64,
    pub retries: u32,
    pub guard_events: u64,
    pub frame_log: Vec<serde_json::Value>,
    pub probe_rows: Vec<ProbeRow>,
}

enum Job {
    /// A frame, and the restart file to write after it when one is due.
    Frame(Box<CapturedFrame>, Option<Box<RestartLog>>),
    /// The run is whole: finish the GIF and the series.
    Finish,
}

/// What the writer did.
#[derive(Debug, Default)]
pub struct WriterReport {
    pub files: Vec<PathBuf>,
    pub restart_writes: u32,
    pub restart_time: Duration,
    /// The frame the restart file on disk holds, if there is one.
    pub restart_frame: Option<u32>,
}

/// Where restart files go and how an error says to resume.
#[derive(Debug, Clone)]
pub struct RestartTarget {
    pub path: PathBuf,
    pub resume_command: String,
    /// The frame of the restart file already there (a resumed run's).
    pub last_frame: Option<u32>,
}

pub struct OutputWriter {
    sender: Option<SyncSender<Job>>,
    handle: Option<JoinHandle<Result<WriterReport>>>,
}

impl OutputWriter {
    /// Starts the thread, which owns `sinks` from now on.
    pub fn start(sinks: OutputSinks, target: RestartTarget) -> Self {
        let (sender, receiver) = sync_channel(FRAMES_IN_FLIGHT);
        let handle = std::thread::Builder::new()
            .name("wgsph outputs".into())
            .spawn(move || write_jobs(sinks, target, receiver))
            .expect("spawn the output thread");
        Self {
            sender: Some(sender),
            handle: Some(handle),
        }
    }

    /// Queues a frame (waits while the queue is full). Fails with the writer's own error once
    /// it has stopped on one.
    pub fn write(&mut self, frame: CapturedFrame, restart: Option<RestartLog>) -> Result<()> {
        let job = Job::Frame(Box::new(frame), restart.map(Box::new));
        let sent = self.sender.as_ref().map(|s| s.send(job).is_ok());
        match sent {
            Some(true) => Ok(()),
            _ => Err(self.stop().err().unwrap_or_else(|| {
                Error::Internal("the output thread stopped without an error".into())
            })),
        }
    }

    /// Writes everything queued, finishes the files and returns what was written.
    pub fn finish(mut self) -> Result<WriterReport> {
        if let Some(sender) = &self.sender {
            // A send fails only when the thread has stopped; its error comes from stop().
            let _ = sender.send(Job::Finish);
        }
        self.stop()
    }

    /// Writes everything queued and stops, leaving the GIF unfinished for a restart.
    pub fn stop(&mut self) -> Result<WriterReport> {
        self.sender.take();
        match self.handle.take() {
            Some(handle) => handle
                .join()
                .unwrap_or_else(|_| Err(Error::Internal("the output thread panicked".into()))),
            None => Ok(WriterReport::default()),
        }
    }
}

impl Drop for OutputWriter {
    /// A run that stops on an error still writes the frames it queued.
    fn drop(&mut self) {
        let _ = self.stop();
    }
}

fn write_jobs(
    mut sinks: OutputSinks,
    mut target: RestartTarget,
    jobs: Receiver<Job>,
) -> Result<WriterReport> {
    let mut report = WriterReport {
        restart_frame: target.last_frame,
        ..Default::default()
    };
    while let Ok(job) = jobs.recv() {
        match job {
            Job::Frame(frame, restart) => {
                sinks
                    .write_frame(&frame)
                    .map_err(|e| with_resume_hint(e, &target))?;
                if let Some(log) = restart {
                    let started = Instant::now();
                    let state = sinks.state().map_err(|e| with_resume_hint(e, &target))?;
                    let number = frame.frame;
                    write_restart(&target.path, *frame, *log, state)
                        .map_err(|e| with_resume_hint(e, &target))?;
                    target.last_frame = Some(number);
                    report.restart_frame = Some(number);
                    report.restart_writes += 1;
                    report.restart_time += started.elapsed();
                }
            }
            Job::Finish => {
                report.files = sinks.finish()?;
                return Ok(report);
            }
        }
    }
    report.files = sinks.files.clone();
    Ok(report)
}

fn write_restart(
    path: &Path,
    frame: CapturedFrame,
    log: RestartLog,
    sinks: SinkState,
) -> Result<PathBuf> {
    let sim = frame.state.ok_or_else(|| {
        Error::Internal("a restart file was due at a frame captured without its state".into())
    })?;
    Restart {
        fingerprints: log.fingerprints,
        frame: frame.frame,
        elapsed_s: log.elapsed_s,
        retries: log.retries,
        guard_events: log.guard_events,
        frame_log: log.frame_log,
        probe_rows: log.probe_rows,
        sinks,
        sim,
    }
    .write(path)
}

/// A failed write (a full disk, a lost folder, a file-size limit) says what is kept and how to
/// go on once the trouble is fixed.
pub fn with_resume_hint(error: Error, target: &RestartTarget) -> Error {
    let Some(frame) = target.last_frame else {
        return error;
    };
    let (path, message, when) = match error {
        Error::Write { path, message } => (path, message, "once that is put right"),
        Error::NoRoom { path, message } => (path, message, "once there is room"),
        error => return error,
    };
    Error::Write {
        path,
        message: format!(
            "{message}. Every complete output and the restart file {} (after frame {frame}) are kept: {when}, resume with: {}",
            target.path.display(),
            target.resume_command
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_says_when_to_resume() {
        let target = RestartTarget {
            path: PathBuf::from("out/restart.bin"),
            resume_command: "wgsph run s.toml --resume".into(),
            last_frame: Some(7),
        };
        let failed = |room: bool| {
            let (path, message) = (PathBuf::from("out/a.png"), "failed".to_string());
            let error = if room {
                Error::NoRoom { path, message }
            } else {
                Error::Write { path, message }
            };
            with_resume_hint(error, &target).to_string()
        };
        assert!(failed(true).contains("once there is room"));
        assert!(failed(false).contains("once that is put right"));
        assert!(failed(true).contains("after frame 7") && failed(true).contains("--resume"));
    }
}
