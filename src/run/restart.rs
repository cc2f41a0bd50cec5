//! Restart files: `restart.bin` beside a run's outputs holds everything needed to go on from
//! its last whole frame, so `wgsph run SCENE --resume` continues an interrupted run and writes
//! the same bytes an uninterrupted run would have.
//!
//! The file is written atomically after a frame's outputs. It holds the simulation's state
//! (`SimSnapshot`), what the run has logged so far (frames, probe rows, the `.pvd` entries, the
//! GIF's length), and three fingerprints that must match to resume: the scene, the outputs
//! chosen and the build's shaders. A checksum over the whole file refuses a damaged one.
//!
//! Layout: `WGSPHRST`, a version, a JSON header, length-prefixed binary sections (the
//! constants, the clock, the particle buffer, the probe state, the probe rows), the FNV-1a
//! checksum of everything before it, `WGSPHEND`.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::export::vtk::PvdEntry;
use crate::scene::{Outputs, Scene};
use crate::sim::params::{Clock, SimParams};
use crate::sim::probes::ProbeRow;
use crate::sim::snapshot::SimSnapshot;

const MAGIC: &[u8; 8] = b"WGSPHRST";
const END: &[u8; 8] = b"WGSPHEND";
const VERSION: u32 = 2;

/// The restart file of a run writing into `out`.
pub fn restart_path(out: &Path) -> PathBuf {
    out.join("restart.bin")
}

/// FNV-1a, 64 bits: a checksum that is the same on every machine and build.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= b as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// What must match for a restart file to be resumed by this run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fingerprints {
    /// The scene as loaded (its file's location aside: a moved scene file is the same scene).
    pub scene: u64,
    /// The outputs the run writes.
    pub outputs: u64,
    /// The compute and render shaders of this build, as composed for the scene.
    pub shaders: u64,
    /// The image size and the frame count, apart from the scene's fingerprint so that a refusal
    /// can name the one that changed (`--size`, `--frames`).
    pub image_size: [u32; 2],
    pub frames: u32,
}

impl Fingerprints {
    pub fn new(scene: &Scene, outputs: Outputs, shaders: &[String]) -> Self {
        let mut located_nowhere = scene.clone();
        located_nowhere.source = PathBuf::new();
        let image_size = [scene.camera.width, scene.camera.height];
        let frames = scene.frame_count();
        (located_nowhere.camera.width, located_nowhere.camera.height) = (0, 0);
        (located_nowhere.duration, located_nowhere.frames) = (0.0, None);
        let mut shader_text = String::from(env!("CARGO_PKG_VERSION"));
        for source in shaders {
            shader_text.push_str(source);
        }
        Self {
            scene: fnv1a(format!("{located_nowhere:?}").as_bytes()),
            outputs: fnv1a(format!("{outputs:?}").as_bytes()),
            shaders: fnv1a(shader_text.as_bytes()),
            image_size,
            frames,
        }
    }
}

/// What the output sinks need to go on: the `.pvd` series so far, the files written and the
/// GIF's length after the restart's frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SinkState {
    pub pvd_entries: Vec<PvdEntry>,
    pub surface_entries: Vec<PvdEntry>,
    pub files: Vec<PathBuf>,
    pub gif_bytes: Option<u64>,
    /// The GIF's temporary file in the output folder (its name is unpredictable).
    pub gif_partial: Option<String>,
}

/// Everything a restart file holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Restart {
    pub fingerprints: Fingerprints,
    /// The last frame whose outputs are complete; the resumed run starts at the next.
    pub frame: u32,
    /// Wall time spent before the restart file was written, over every piece of the run.
    pub elapsed_s: f64,
    pub retries: u32,
    pub guard_events: u64,
    pub frame_log: Vec<serde_json::Value>,
    pub probe_rows: Vec<ProbeRow>,
    pub sinks: SinkState,
    pub sim: SimSnapshot,
}

fn pvd_json(entries: &[PvdEntry]) -> serde_json::Value {
    entries
        .iter()
        .map(|e| serde_json::json!({"time": e.time, "file": e.file}))
        .collect()
}

fn put_section(out: &mut Vec<u8>, bytes: Option<&[u8]>) {
    match bytes {
        Some(b) => {
            out.extend_from_slice(&(b.len() as u64).to_le_bytes());
            out.extend_from_slice(b);
        }
        None => out.extend_from_slice(&u64::MAX.to_le_bytes()),
    }
}

impl Restart {
    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let header = serde_json::json!({
            "build": env!("CARGO_PKG_VERSION"),
            "scene_fingerprint": format!("{:016x}", self.fingerprints.scene),
            "outputs_fingerprint": format!("{:016x}", self.fingerprints.outputs),
            "shader_fingerprint": format!("{:016x}", self.fingerprints.shaders),
            "image_size": self.fingerprints.image_size,
            "frames": self.fingerprints.frames,
            "frame": self.frame,
            "elapsed_s": self.elapsed_s,
            "retries": self.retries,
            "guard_events": self.guard_events,
            "steps_done": self.sim.steps_done,
            "dfsph": self.sim.dfsph.map(|(recorded, redone)| serde_json::json!({
                "recorded_iterations": recorded, "redone_frames": redone})),
            "frame_log": self.frame_log,
            "pvd_entries": pvd_json(&self.sinks.pvd_entries),
            "surface_entries": pvd_json(&self.sinks.surface_entries),
            "files": self.sinks.files,
            "gif_bytes": self.sinks.gif_bytes,
            "gif_partial": self.sinks.gif_partial,
            "probe_row_width": self.probe_rows.first().map(|r| r.values.len()),
        })
        .to_string();
        let mut out = Vec::with_capacity(self.sim.particles.len() + header.len() + 4096);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        put_section(&mut out, Some(header.as_bytes()));
        put_section(&mut out, Some(bytemuck::bytes_of(&self.sim.params)));
        put_section(&mut out, self.sim.clock.as_ref().map(bytemuck::bytes_of));
        put_section(&mut out, Some(&self.sim.particles));
        put_section(&mut out, self.sim.probe_state.as_deref());
        let rows: Vec<u8> = self
            .probe_rows
            .iter()
            .flat_map(|r| std::iter::once(r.time).chain(r.values.iter().copied()))
            .flat_map(f32::to_le_bytes)
            .collect();
        put_section(&mut out, Some(&rows));
        let checksum = fnv1a(&out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out.extend_from_slice(END);
        out
    }

    /// Writes the file atomically: a crash while writing leaves the previous one.
    pub fn write(&self, path: &Path) -> Result<PathBuf> {
        let bytes = self.to_bytes();
        crate::export::write_atomically(path, |w| {
            use std::io::Write;
            w.write_all(&bytes)
                .map_err(|e| crate::export::io_error(path, e))
        })
    }

    /// Reads a restart file and checks that this run can resume it.
    pub fn read(path: &Path, expected: Fingerprints) -> Result<Self> {
        let bytes = std::fs::read(path).map_err(|e| Error::Restart {
            path: path.to_path_buf(),
            problem: if e.kind() == std::io::ErrorKind::NotFound {
                "not found: there is nothing to resume (the run finished, or never wrote one); run without --resume".into()
            } else {
                format!("cannot be read: {e}")
            },
        })?;
        let restart = Self::from_bytes(&bytes).map_err(|problem| Error::Restart {
            path: path.to_path_buf(),
            problem,
        })?;
        let refuse = |problem: &str| Error::Restart {
            path: path.to_path_buf(),
            problem: problem.into(),
        };
        let (was, now) = (restart.fingerprints, expected);
        if was.image_size != now.image_size {
            return Err(refuse(&format!(
                "it was written at an image size of {}x{}, and this run asks for {}x{} (--size or [camera] width and height); resume with the same size",
                was.image_size[0], was.image_size[1], now.image_size[0], now.image_size[1]
            )));
        }
        if was.frames != now.frames {
            return Err(refuse(&format!(
                "it was written by a run of {} frames, and this run has {} (--frames or [time] duration); resume with the same length",
                was.frames, now.frames
            )));
        }
        if restart.fingerprints.scene != expected.scene {
            return Err(refuse("it was written for another scene (or the scene file has changed since); resume with the scene it was written for, or run without --resume"));
        }
        if restart.fingerprints.outputs != expected.outputs {
            return Err(refuse("it was written by a run with other outputs (--outputs or --no-* flags); resume with the same ones"));
        }
        if restart.fingerprints.shaders != expected.shaders {
            return Err(refuse("it was written by an incompatible build of wgsph (its shaders differ from this build's); finish the run with that build, or run without --resume"));
        }
        Ok(restart)
    }

    /// Parses the bytes; the error says what is wrong with them.
    pub fn from_bytes(bytes: &[u8]) -> std::result::Result<Self, String> {
        let body = checked_body(bytes)?;
        let mut sections = Sections {
            bytes: body,
            at: 12,
        };
        let header: serde_json::Value =
            serde_json::from_slice(sections.next()?.ok_or("its header is missing")?)
                .map_err(|e| format!("its header is not valid: {e}"))?;
        let params_bytes = sections.next()?.ok_or("its constants are missing")?;
        let params: SimParams = bytemuck::pod_read_unaligned(
            params_bytes
                .get(..std::mem::size_of::<SimParams>())
                .filter(|b| b.len() == params_bytes.len())
                .ok_or("its constants have the wrong size")?,
        );
        let clock = sections
            .next()?
            .map(|b| {
                (b.len() == std::mem::size_of::<Clock>())
                    .then(|| bytemuck::pod_read_unaligned::<Clock>(b))
                    .ok_or("its clock has the wrong size")
            })
            .transpose()?;
        let particles = sections
            .next()?
            .ok_or("its particles are missing")?
            .to_vec();
        let probe_state = sections.next()?.map(<[u8]>::to_vec);
        let row_bytes = sections.next()?.ok_or("its probe rows are missing")?;
        let field = |name: &str| header.get(name).ok_or(format!("its header lacks {name}"));
        let number = |name: &str| -> std::result::Result<u64, String> {
            field(name)?
                .as_u64()
                .ok_or(format!("its header's {name} is not a count"))
        };
        let hex = |name: &str| -> std::result::Result<u64, String> {
            field(name)?
                .as_str()
                .and_then(|s| u64::from_str_radix(s, 16).ok())
                .ok_or(format!("its header's {name} is not a fingerprint"))
        };
        let entries = |name: &str| -> std::result::Result<Vec<PvdEntry>, String> {
            field(name)?
                .as_array()
                .ok_or(format!("its header's {name} is not a list"))?
                .iter()
                .map(|e| {
                    Some(PvdEntry {
                        time: e.get("time")?.as_f64()?,
                        file: e.get("file")?.as_str()?.to_string(),
                    })
                })
                .collect::<Option<_>>()
                .ok_or(format!("its header's {name} are not .pvd entries"))
        };
        let probe_rows = probe_rows(row_bytes, field("probe_row_width")?.as_u64());
        let dfsph = dfsph_recording(field("dfsph")?)?;
        Ok(Self {
            fingerprints: Fingerprints {
                scene: hex("scene_fingerprint")?,
                outputs: hex("outputs_fingerprint")?,
                shaders: hex("shader_fingerprint")?,
                image_size: serde_json::from_value(field("image_size")?.clone())
                    .map_err(|e| format!("its header's image size is not valid: {e}"))?,
                frames: number("frames")? as u32,
            },
            frame: number("frame")? as u32,
            elapsed_s: field("elapsed_s")?.as_f64().unwrap_or(0.0),
            retries: number("retries")? as u32,
            guard_events: number("guard_events")?,
            frame_log: field("frame_log")?
                .as_array()
                .cloned()
                .ok_or("its header's frame log is not a list")?,
            probe_rows,
            sinks: SinkState {
                pvd_entries: entries("pvd_entries")?,
                surface_entries: entries("surface_entries")?,
                files: serde_json::from_value(field("files")?.clone())
                    .map_err(|e| format!("its header's file list is not valid: {e}"))?,
                gif_bytes: field("gif_bytes")?.as_u64(),
                gif_partial: header
                    .get("gif_partial")
                    .and_then(|v| v.as_str())
                    .map(str::to_string),
            },
            sim: SimSnapshot {
                steps_done: number("steps_done")?,
                clock,
                params,
                particles,
                probe_state,
                dfsph,
            },
        })
    }
}

/// The restart file's body (past its magic, up to its checksum) once its magic, end marker,
/// checksum and format version have been checked.
fn checked_body(bytes: &[u8]) -> std::result::Result<&[u8], String> {
    let min = MAGIC.len() + 4 + 16;
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a wgsph restart file".into());
    }
    if bytes.len() < min || &bytes[bytes.len() - END.len()..] != END {
        return Err(format!(
            "truncated ({} bytes, without its end marker): the run that wrote it was stopped while writing, or the file was cut",
            bytes.len()
        ));
    }
    let body = &bytes[..bytes.len() - END.len() - 8];
    let stored = u64::from_le_bytes(
        bytes[body.len()..body.len() + 8]
            .try_into()
            .expect("8 bytes"),
    );
    if fnv1a(body) != stored {
        return Err("its checksum does not match: the file is corrupted".into());
    }
    let version = u32::from_le_bytes(body[8..12].try_into().expect("4 bytes"));
    if version != VERSION {
        return Err(format!(
            "format version {version}, this build reads version {VERSION}"
        ));
    }
    Ok(body)
}

/// The probe rows as stored: `width` values after each row's time, all little-endian f32.
fn probe_rows(row_bytes: &[u8], width: Option<u64>) -> Vec<ProbeRow> {
    match width {
        Some(width) => {
            let values: Vec<f32> = row_bytes
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
                .collect();
            values
                .chunks_exact(width as usize + 1)
                .map(|row| ProbeRow {
                    time: row[0],
                    values: row[1..].to_vec(),
                })
                .collect()
        }
        None => Vec::new(),
    }
}

/// The DFSPH solver's recorded iterations and redone frames, from the header's `dfsph`.
fn dfsph_recording(
    dfsph: &serde_json::Value,
) -> std::result::Result<Option<([u32; 2], u32)>, String> {
    Ok(match dfsph {
        serde_json::Value::Null => None,
        d => {
            let recorded = d
                .get("recorded_iterations")
                .and_then(|r| serde_json::from_value::<[u32; 2]>(r.clone()).ok())
                .ok_or("its header's DFSPH recording is not valid")?;
            let redone = d
                .get("redone_frames")
                .and_then(|r| r.as_u64())
                .ok_or("its header's DFSPH redo count is not valid")?;
            Some((recorded, redone as u32))
        }
    })
}

/// Length-prefixed sections, in order; `u64::MAX` marks an absent one.
struct Sections<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Sections<'a> {
    fn next(&mut self) -> std::result::Result<Option<&'a [u8]>, String> {
        let damaged = || "its sections are damaged".to_string();
        let len_bytes = self.bytes.get(self.at..self.at + 8).ok_or_else(damaged)?;
        let len = u64::from_le_bytes(len_bytes.try_into().expect("8 bytes"));
        self.at += 8;
        if len == u64::MAX {
            return Ok(None);
        }
        let end = self.at.checked_add(len as usize).ok_or_else(damaged)?;
        let section = self.bytes.get(self.at..end).ok_or_else(damaged)?;
        self.at = end;
        Ok(Some(section))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Restart {
        Restart {
            fingerprints: Fingerprints {
                scene: 1,
                outputs: 2,
                shaders: 3,
                image_size: [96, 64],
                frames: 12,
            },
            frame: 4,
            elapsed_s: 1.5,
            retries: 1,
            guard_events: 7,
            frame_log: vec![serde_json::json!({"frame": 0})],
            probe_rows: vec![ProbeRow {
                time: 0.25,
                values: vec![1.0, f32::NAN],
            }],
            sinks: SinkState {
                pvd_entries: vec![PvdEntry {
                    time: 0.1,
                    file: "vtk/frame_00001.vtu".into(),
                }],
                surface_entries: Vec::new(),
                files: vec![PathBuf::from("out/x/frames/frame_00000.png")],
                gif_bytes: Some(1234),
                gif_partial: Some(".dam_break.gif.a1B2c3.partial".into()),
            },
            sim: SimSnapshot {
                steps_done: 40,
                clock: None,
                params: bytemuck::Zeroable::zeroed(),
                particles: (0..=255).collect(),
                probe_state: Some(vec![9; 32]),
                dfsph: Some(([3, 4], 1)),
            },
        }
    }

    #[test]
    fn round_trips_every_field() {
        let restart = sample();
        let back = Restart::from_bytes(&restart.to_bytes()).unwrap();
        // NaN probe values compare by bits.
        assert_eq!(back.probe_rows[0].values[1].to_bits(), f32::NAN.to_bits());
        let (mut back, mut expected) = (back, restart);
        assert_eq!(back.probe_rows[0].values[0], 1.0);
        assert_eq!(back.probe_rows[0].time, 0.25);
        back.probe_rows.clear();
        expected.probe_rows.clear();
        assert_eq!(back, expected);
    }

    #[test]
    fn refuses_damaged_and_foreign_bytes() {
        let bytes = sample().to_bytes();
        let mut flipped = bytes.clone();
        flipped[100] ^= 1;
        assert!(Restart::from_bytes(&flipped)
            .unwrap_err()
            .contains("checksum"));
        assert!(Restart::from_bytes(&bytes[..bytes.len() - 3])
            .unwrap_err()
            .contains("truncated"));
        assert!(Restart::from_bytes(b"PNG not a restart")
            .unwrap_err()
            .contains("not a wgsph restart file"));
    }
}
