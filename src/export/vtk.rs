//! VTK XML UnstructuredGrid (`.vtu`, one vertex cell per particle, zlib-compressed inline base64
//! arrays) and the `.pvd` collection that makes a folder of frames a ParaView animation.

use std::io::Write;
use std::path::{Path, PathBuf};

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};

use crate::error::Result;
use crate::export::atomic::io_error;
use crate::export::vtu_encode::xml_escape;
use crate::export::{by_id, write_atomically};
use crate::sim::params::Particle;

/// An inline unstructured grid of `points` (x, y, z each) and cells of one `kind`, each of
/// `per_cell` consecutive points, with their attributes.
pub fn unstructured_grid(
    title: &str,
    points: Vec<f32>,
    kind: CellType,
    per_cell: u64,
    data: Attributes,
) -> Vtk {
    let cells = points.len() as u64 / 3 / per_cell;
    unstructured_cells(
        title,
        points,
        (0..cells * per_cell).collect(),
        kind,
        per_cell,
        data,
    )
}

/// As `unstructured_grid`, with the cells' point indices given (`per_cell` each).
pub fn unstructured_cells(
    title: &str,
    points: Vec<f32>,
    connectivity: Vec<u64>,
    kind: CellType,
    per_cell: u64,
    data: Attributes,
) -> Vtk {
    let cells = connectivity.len() as u64 / per_cell;
    Vtk {
        version: Version::new_xml(1, 0),
        title: title.to_string(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: points.into(),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity,
                    offsets: (1..=cells).map(|k| per_cell * k).collect(),
                },
                types: vec![kind; cells as usize],
            },
            data,
        }),
    }
}

/// The particle state as a vtkio model: points, vertex cells and the point arrays
/// `id` (UInt32), `velocity`, `speed`, `density`, `pressure` (Float32), ordered by id.
pub fn particles_to_vtk(particles: &[Particle], title: &str) -> Vtk {
    let particles = by_id(particles);
    let points: Vec<f32> = particles.iter().flat_map(|p| p.position).collect();
    let velocity: Vec<f32> = particles.iter().flat_map(|p| p.velocity).collect();
    let arrays = vec![
        Attribute::scalars("id", 1).with_data(particles.iter().map(|p| p.id).collect::<Vec<u32>>()),
        Attribute::vectors("velocity").with_data(velocity),
        Attribute::scalars("speed", 1)
            .with_data(particles.iter().map(|p| p.speed()).collect::<Vec<f32>>()),
        Attribute::scalars("density", 1)
            .with_data(particles.iter().map(|p| p.density).collect::<Vec<f32>>()),
        Attribute::scalars("pressure", 1)
            .with_data(particles.iter().map(|p| p.pressure).collect::<Vec<f32>>()),
    ];
    unstructured_grid(
        title,
        points,
        CellType::Vertex,
        1,
        Attributes {
            point: arrays,
            cell: vec![],
        },
    )
}

/// Writes one frame as `.vtu`.
pub fn write_vtu(path: &Path, particles: &[Particle], title: &str) -> Result<PathBuf> {
    write_model(path, &particles_to_vtk(particles, title))
}

/// The obstacle boxes as a vtkio model: one hexahedron cell each (VTK's corner order), with
/// the cell array `obstacle` (its index in the scene).
pub fn obstacles_to_vtk(boxes: &[crate::scene::Aabb], title: &str) -> Vtk {
    let mut points = Vec::with_capacity(boxes.len() * 24);
    for b in boxes {
        let (lo, hi) = (b.min, b.max);
        for (x, y, z) in [
            (lo.x, lo.y, lo.z),
            (hi.x, lo.y, lo.z),
            (hi.x, hi.y, lo.z),
            (lo.x, hi.y, lo.z),
            (lo.x, lo.y, hi.z),
            (hi.x, lo.y, hi.z),
            (hi.x, hi.y, hi.z),
            (lo.x, hi.y, hi.z),
        ] {
            points.extend([x, y, z]);
        }
    }
    unstructured_grid(
        title,
        points,
        CellType::Hexahedron,
        8,
        Attributes {
            point: vec![],
            cell: vec![Attribute::scalars("obstacle", 1)
                .with_data((0..boxes.len() as u32).collect::<Vec<u32>>())],
        },
    )
}

/// Writes the obstacles as `.vtu`, once a run: they do not move.
pub fn write_obstacles_vtu(
    path: &Path,
    boxes: &[crate::scene::Aabb],
    title: &str,
) -> Result<PathBuf> {
    write_model(path, &obstacles_to_vtk(boxes, title))
}

/// Writes a model built by this module (an unstructured grid of one inline piece) as `.vtu`.
pub fn write_model(path: &Path, vtk: &Vtk) -> Result<PathBuf> {
    let document = crate::export::vtu_encode::encode_unstructured_grid(vtk).map_err(|message| {
        crate::error::Error::Write {
            path: path.to_path_buf(),
            message,
        }
    })?;
    write_atomically(path, |w| {
        w.write_all(document.as_bytes())
            .map_err(|e| io_error(path, e))
    })
}

/// One `<DataSet>` of a `.pvd` collection: a simulated time and a file relative to the `.pvd`.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    pub time: f64,
    pub file: String,
}

/// Writes the ParaView collection listing every frame with its simulated time.
pub fn write_pvd(path: &Path, entries: &[PvdEntry]) -> Result<PathBuf> {
    write_atomically(path, |w| {
        let mut text = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for entry in entries {
            text.push_str(&format!(
                "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                entry.time,
                xml_escape(&entry.file)
            ));
        }
        text.push_str("  </Collection>\n</VTKFile>\n");
        w.write_all(text.as_bytes()).map_err(|e| io_error(path, e))
    })
}

/// The most a zlib stream expands (deflate's limit is about 1032:1), to bound what a file of a
/// given length can hold.
const MAX_EXPANSION: u64 = 1100;

/// Refuses a VTK XML file whose headers claim more data than its length can hold, before a
/// reader allocates what they claim: the counts of points and cells, and each inline binary
/// array's block header (VTK's layout: block count, block size, last block's size, then the
/// compressed sizes; or, uncompressed, the byte count).
pub fn check_declared_sizes(bytes: &[u8]) -> std::result::Result<(), String> {
    use base64::Engine as _;
    let text = String::from_utf8_lossy(bytes);
    let len = bytes.len() as u64;
    let most = len.saturating_mul(MAX_EXPANSION);
    let attribute = |from: &str, name: &str| -> Option<String> {
        let start = from.find(&format!("{name}=\""))? + name.len() + 2;
        Some(from[start..].split('"').next()?.to_string())
    };
    if text.contains("<AppendedData") {
        return Err("appended data is not read; save it with inline binary or ASCII arrays".into());
    }
    let header_bytes: usize = match attribute(&text, "header_type").as_deref() {
        None | Some("UInt32") => 4,
        Some("UInt64") => 8,
        Some(other) => {
            return Err(format!(
                "its header_type {other:?} is neither UInt32 nor UInt64"
            ))
        }
    };
    let compressed = attribute(&text, "compressor").is_some();
    for key in ["NumberOfPoints", "NumberOfCells"] {
        for (at, _) in text.match_indices(&format!("{key}=\"")) {
            let value = attribute(&text[at..], key).unwrap_or_default();
            let count: u64 = value
                .trim()
                .parse()
                .map_err(|_| format!("its {key} {value:?} is not a count"))?;
            if count > most {
                return Err(format!(
                    "it declares {count} for {key}, more than a file of {len} bytes can hold"
                ));
            }
        }
    }
    let word = |b: &[u8], i: usize| -> u64 {
        let mut w = [0u8; 8];
        w[..header_bytes].copy_from_slice(&b[i * header_bytes..(i + 1) * header_bytes]);
        u64::from_le_bytes(w)
    };
    for (at, _) in text.match_indices("format=\"binary\"") {
        let rest = &text[at..];
        let Some(open) = rest.find('>') else { continue };
        let data = rest[open + 1..].split('<').next().unwrap_or("").trim();
        let data_bytes = data.len() as u64 * 3 / 4;
        // The first words of the header: three when compressed, one when not.
        let words = if compressed { 3 } else { 1 };
        let chars = (words * header_bytes).div_ceil(3) * 4;
        let head = base64::engine::general_purpose::STANDARD_NO_PAD
            .decode(
                data.get(..chars)
                    .ok_or("an inline array is shorter than its header")?,
            )
            .map_err(|_| "an inline array's header is not base64".to_string())?;
        if compressed {
            let (blocks, block, last) = (word(&head, 0), word(&head, 1), word(&head, 2));
            let full = if last == 0 { block } else { last };
            let claimed = blocks
                .checked_sub(1)
                .map_or(Some(0), |n| n.checked_mul(block)?.checked_add(full));
            let header_fits = blocks.saturating_mul(header_bytes as u64) <= data_bytes;
            if !header_fits || block > most || claimed.is_none_or(|c| c > most) {
                return Err(format!(
                    "an array's header claims {blocks} blocks of {block} bytes, more than a file of {len} bytes can hold: the file is damaged"
                ));
            }
        } else {
            let claimed = word(&head, 0);
            if claimed > data_bytes {
                return Err(format!(
                    "an array's header claims {claimed} bytes, more than its {data_bytes} bytes of data: the file is damaged"
                ));
            }
        }
    }
    Ok(())
}

/// Reads a particle state back from a `.vtu` this module wrote (points, `id`, `velocity`,
/// `density`, `pressure`), for `wgsph inspect` and analyses of finished runs.
pub fn read_vtu(path: &Path) -> Result<Vec<Particle>> {
    let bytes = std::fs::read(path).map_err(|e| crate::error::Error::Read {
        path: path.to_path_buf(),
        message: format!("cannot be read: {e}"),
    })?;
    read_vtu_bytes(path, &bytes)
}

thread_local! {
    /// Whether a panic on this thread is being caught as a damaged file's error.
    static CATCHING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// `read` under `catch_unwind`, its panic message kept off stderr: the panic hook is wrapped
/// once, and stays quiet only on the thread that is catching, so other threads' panics are
/// reported as ever.
fn catch_quietly<T>(read: impl FnOnce() -> T + std::panic::UnwindSafe) -> std::thread::Result<T> {
    static WRAPPED: std::sync::Once = std::sync::Once::new();
    WRAPPED.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CATCHING.with(std::cell::Cell::get) {
                previous(info);
            }
        }));
    });
    CATCHING.with(|c| c.set(true));
    let result = std::panic::catch_unwind(read);
    CATCHING.with(|c| c.set(false));
    result
}

/// `read_vtu` on a file's bytes; `path` names it in errors.
pub fn read_vtu_bytes(path: &Path, text: &[u8]) -> Result<Vec<Particle>> {
    use vtkio::model::IOBuffer;
    let bad = |message: String| crate::error::Error::Read {
        path: path.to_path_buf(),
        message,
    };
    check_declared_sizes(text).map_err(bad)?;
    // The sizes are bounded above; vtkio's own checks may still panic on a crafted file, and
    // a panic here is a damaged file, not a bug of this program.
    let parsed = catch_quietly(|| Vtk::parse_xml(std::io::BufReader::new(text)));
    let vtk = parsed
        .map_err(|_| bad("not a readable VTK file: its structure is damaged".into()))?
        .map_err(|e| bad(format!("not a readable VTK file: {e}")))?;
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        return Err(bad("not an UnstructuredGrid".into()));
    };
    let piece = pieces
        .into_iter()
        .next()
        .ok_or_else(|| bad("holds no piece".into()))?
        .into_loaded_piece_data(None)
        .map_err(|e| bad(format!("cannot load its piece: {e}")))?;
    let f32s = |buffer: &IOBuffer, what: &str| match buffer {
        IOBuffer::F32(v) => Ok(v.clone()),
        other => Err(bad(format!(
            "{what} should be Float32, is {:?}",
            other.scalar_type()
        ))),
    };
    let array = |name: &str| {
        piece
            .data
            .point
            .iter()
            .find_map(|a| match a {
                Attribute::DataArray(d) if d.name == name => Some(d.data.clone()),
                _ => None,
            })
            .ok_or_else(|| bad(format!("has no point array `{name}`")))
    };
    let points = f32s(&piece.points, "points")?;
    let velocity = f32s(&array("velocity")?, "velocity")?;
    let density = f32s(&array("density")?, "density")?;
    let pressure = f32s(&array("pressure")?, "pressure")?;
    let ids = match array("id")? {
        IOBuffer::U32(v) => v,
        other => {
            return Err(bad(format!(
                "id should be UInt32, is {:?}",
                other.scalar_type()
            )))
        }
    };
    let n = ids.len();
    if points.len() != 3 * n || velocity.len() != 3 * n || density.len() != n || pressure.len() != n
    {
        return Err(bad("its arrays disagree in length".into()));
    }
    Ok((0..n)
        .map(|i| {
            let mut p = Particle::new(
                ids[i],
                [points[3 * i], points[3 * i + 1], points[3 * i + 2]],
                [velocity[3 * i], velocity[3 * i + 1], velocity[3 * i + 2]],
            );
            p.density = density[i];
            p.pressure = pressure[i];
            p
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn particles(n: u32) -> Vec<Particle> {
        (0..n)
            .map(|i| {
                let f = i as f32;
                let mut p = Particle::new(
                    i,
                    [(0.37 * f).sin(), (0.11 * f).cos(), 1e-4 * f],
                    [0.1 * f.sin(), -0.2, 1e-5 * f],
                );
                p.density = 1000.0 + (0.7 * f).sin();
                p.pressure = 50.0 * (0.3 * f).cos();
                p
            })
            .collect()
    }

    #[test]
    fn particles_read_back_exactly_through_vtkio() {
        let dir = tempfile::tempdir().unwrap();
        // 8,192 particles make the cells' offsets exactly two full blocks.
        for n in [0, 1, 432, 8192, 20_000] {
            let path = dir.path().join(format!("frame_{n}.vtu"));
            let written = particles(n);
            write_vtu(&path, &written, "round trip").unwrap();
            let read = read_vtu(&path).unwrap();
            assert_eq!(read.len(), written.len(), "{n} particles");
            for (a, b) in read.iter().zip(&written) {
                assert_eq!(
                    (a.id, a.position, a.velocity, a.density, a.pressure),
                    (b.id, b.position, b.velocity, b.density, b.pressure),
                    "{n} particles"
                );
            }
        }
    }
}
