//! Serialises the vtkio unstructured grids this crate builds as VTK XML (`.vtu`): inline
//! base64 arrays, zlib-compressed in blocks of `BLOCK_BYTES` with a UInt64 block header, the
//! layout VTK's own writers use. vtkio 0.7's writer feeds its compressor one value at a time
//! and starts a fresh one for every block, so at a few thousand particles its fixed costs
//! outweighed the data; this one compresses each whole block with one reused compressor.

use std::fmt::Write as _;

use base64::Engine as _;
use flate2::{Compress, Compression, FlushCompress, Status};
use vtkio::model::{Attribute, DataSet, ElementType, IOBuffer, Piece, VertexNumbers, Vtk};

/// Uncompressed bytes per compressed block (as VTK's writers).
pub const BLOCK_BYTES: usize = 32768;

/// The document for `vtk`, which must be an unstructured grid of one inline piece whose
/// attributes are data arrays (what `crate::export::vtk` builds); anything else is refused
/// with a reason.
pub fn encode_unstructured_grid(vtk: &Vtk) -> Result<String, String> {
    let DataSet::UnstructuredGrid { pieces, .. } = &vtk.data else {
        return Err("only unstructured grids are written".into());
    };
    let [Piece::Inline(piece)] = pieces.as_slice() else {
        return Err("only one inline piece is written".into());
    };
    let VertexNumbers::XML {
        connectivity,
        offsets,
    } = &piece.cells.cell_verts
    else {
        return Err("cells must be in the XML form (connectivity and offsets)".into());
    };
    let points = piece.points.len() / 3;
    let cells = piece.cells.types.len();
    let mut encoder = BlockEncoder::new();
    let mut out = String::with_capacity(4 * piece.points.len() + 1024);
    out.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"><UnstructuredGrid>",
    );
    let _ = write!(
        out,
        "<Piece NumberOfPoints=\"{points}\" NumberOfCells=\"{cells}\">"
    );
    attribute_data(&mut out, &mut encoder, "PointData", &piece.data.point)?;
    attribute_data(&mut out, &mut encoder, "CellData", &piece.data.cell)?;
    out.push_str("<Points>");
    data_array(&mut out, &mut encoder, "Points", 3, &piece.points)?;
    out.push_str("</Points><Cells>");
    let u64s = |v: &[u64]| ("UInt64", le_bytes(v, u64::to_le_bytes));
    write_data_array(
        &mut out,
        &mut encoder,
        "connectivity",
        1,
        u64s(connectivity),
    )?;
    write_data_array(&mut out, &mut encoder, "offsets", 1, u64s(offsets))?;
    let types: Vec<u8> = piece.cells.types.iter().map(|&t| t as u8).collect();
    write_data_array(&mut out, &mut encoder, "types", 1, ("UInt8", types))?;
    out.push_str("</Cells></Piece></UnstructuredGrid></VTKFile>\n");
    Ok(out)
}

fn attribute_data(
    out: &mut String,
    encoder: &mut BlockEncoder,
    element: &str,
    arrays: &[Attribute],
) -> Result<(), String> {
    if arrays.is_empty() {
        return Ok(());
    }
    let mut arrays_of = Vec::with_capacity(arrays.len());
    for attribute in arrays {
        match attribute {
            Attribute::DataArray(array) => arrays_of.push(array),
            Attribute::Field { name, .. } => {
                return Err(format!("field attribute `{name}` is legacy-only"))
            }
        }
    }
    // The first scalar and the first vector array are the active ones, as vtkio marks them.
    let active = |wanted: fn(&ElementType) -> bool| {
        arrays_of
            .iter()
            .find(|a| wanted(&a.elem))
            .map(|a| a.name.as_str())
    };
    let _ = write!(out, "<{element}");
    if let Some(name) = active(|e| matches!(e, ElementType::Scalars { .. })) {
        let _ = write!(out, " Scalars=\"{}\"", xml_escape(name));
    }
    if let Some(name) = active(|e| matches!(e, ElementType::Vectors)) {
        let _ = write!(out, " Vectors=\"{}\"", xml_escape(name));
    }
    out.push('>');
    for array in arrays_of {
        data_array(
            out,
            encoder,
            &array.name,
            array.elem.num_comp(),
            &array.data,
        )?;
    }
    let _ = write!(out, "</{element}>");
    Ok(())
}

fn data_array(
    out: &mut String,
    encoder: &mut BlockEncoder,
    name: &str,
    components: u32,
    data: &IOBuffer,
) -> Result<(), String> {
    let typed = little_endian(data).ok_or_else(|| {
        format!(
            "array `{name}` has values of type {:?}, which is not written",
            data.scalar_type()
        )
    })?;
    write_data_array(out, encoder, name, components, typed)
}

/// One `<DataArray>` of values of VTK's type `type_name`, given as their little-endian bytes.
fn write_data_array(
    out: &mut String,
    encoder: &mut BlockEncoder,
    name: &str,
    components: u32,
    (type_name, bytes): (&str, Vec<u8>),
) -> Result<(), String> {
    let _ = write!(
        out,
        "<DataArray type=\"{type_name}\" Name=\"{}\"",
        xml_escape(name)
    );
    if components != 1 {
        let _ = write!(out, " NumberOfComponents=\"{components}\"");
    }
    out.push_str(" format=\"binary\">");
    encoder.encode(&bytes, out)?;
    out.push_str("</DataArray>");
    Ok(())
}

fn le_bytes<T: Copy, const N: usize>(v: &[T], to: fn(T) -> [u8; N]) -> Vec<u8> {
    let mut out = Vec::with_capacity(v.len() * N);
    for &x in v {
        out.extend_from_slice(&to(x));
    }
    out
}

/// VTK's type name and the values' little-endian bytes.
fn little_endian(data: &IOBuffer) -> Option<(&'static str, Vec<u8>)> {
    Some(match data {
        IOBuffer::U8(v) => ("UInt8", v.clone()),
        IOBuffer::U32(v) => ("UInt32", le_bytes(v, u32::to_le_bytes)),
        IOBuffer::I32(v) => ("Int32", le_bytes(v, i32::to_le_bytes)),
        IOBuffer::U64(v) => ("UInt64", le_bytes(v, u64::to_le_bytes)),
        IOBuffer::I64(v) => ("Int64", le_bytes(v, i64::to_le_bytes)),
        IOBuffer::F32(v) => ("Float32", le_bytes(v, f32::to_le_bytes)),
        IOBuffer::F64(v) => ("Float64", le_bytes(v, f64::to_le_bytes)),
        _ => return None,
    })
}

/// The block size for an array of `len` bytes: `BLOCK_BYTES`, or a little less where that
/// would fill the last block exactly. VTK reads a last-block size of zero as a full block and
/// vtkio as an empty one, so every array is written with a partial last block, which both read
/// alike.
fn block_size(len: usize) -> usize {
    if len == 0 {
        return BLOCK_BYTES;
    }
    (0..)
        .map(|k| BLOCK_BYTES - 8 * k)
        .find(|&size| !len.is_multiple_of(size))
        .expect("some size below BLOCK_BYTES leaves a remainder")
}

/// One zlib compressor, reset for every block.
struct BlockEncoder {
    compress: Compress,
    compressed: Vec<u8>,
}

impl BlockEncoder {
    fn new() -> Self {
        Self {
            compress: Compress::new(Compression::fast(), true),
            compressed: Vec::new(),
        }
    }

    /// Appends the header (block count, block size, last block's size, each block's
    /// compressed size: UInt64 each) and the compressed blocks, each base64-encoded apart.
    fn encode(&mut self, bytes: &[u8], out: &mut String) -> Result<(), String> {
        let block_bytes = block_size(bytes.len());
        // An empty array is one empty block (a block count of zero breaks vtkio's reader).
        let blocks: Vec<&[u8]> = if bytes.is_empty() {
            vec![bytes]
        } else {
            bytes.chunks(block_bytes).collect()
        };
        let mut header = Vec::with_capacity(8 * (3 + blocks.len()));
        for value in [blocks.len(), block_bytes, bytes.len() % block_bytes] {
            header.extend_from_slice(&(value as u64).to_le_bytes());
        }
        self.compressed.clear();
        for block in &blocks {
            let before = self.compressed.len();
            self.compress.reset();
            let start = self.compress.total_in();
            // zlib's bound for one deflate stream of this size, with its header and checksum.
            self.compressed
                .reserve(block.len() + block.len() / 1000 + 64);
            loop {
                let consumed = (self.compress.total_in() - start) as usize;
                let status = self
                    .compress
                    .compress_vec(
                        &block[consumed..],
                        &mut self.compressed,
                        FlushCompress::Finish,
                    )
                    .map_err(|e| format!("zlib: {e}"))?;
                match status {
                    Status::StreamEnd => break,
                    Status::Ok | Status::BufError => self.compressed.reserve(BLOCK_BYTES),
                }
            }
            header.extend_from_slice(&((self.compressed.len() - before) as u64).to_le_bytes());
        }
        let engine = base64::engine::general_purpose::STANDARD;
        engine.encode_string(&header, out);
        engine.encode_string(&self.compressed, out);
        Ok(())
    }
}

/// Escapes the characters XML attributes cannot hold.
pub(crate) fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_array_ends_in_a_partial_block() {
        assert_eq!(block_size(0), BLOCK_BYTES);
        assert_eq!(block_size(1), BLOCK_BYTES);
        assert_eq!(block_size(BLOCK_BYTES + 4), BLOCK_BYTES);
        for len in [BLOCK_BYTES, 2 * BLOCK_BYTES, 7 * BLOCK_BYTES] {
            let size = block_size(len);
            assert!(
                size < BLOCK_BYTES && size.is_multiple_of(8) && !len.is_multiple_of(size),
                "{len}: {size}"
            );
        }
    }

    #[test]
    fn header_counts_the_blocks_and_their_compressed_sizes() {
        let engine = base64::engine::general_purpose::STANDARD;
        let bytes: Vec<u8> = (0..3 * BLOCK_BYTES + 100)
            .map(|i| (i % 251) as u8)
            .collect();
        let mut text = String::new();
        BlockEncoder::new().encode(&bytes, &mut text).unwrap();
        // Four blocks: a header of seven UInt64 (56 bytes, 76 base64 characters with padding).
        let header = engine.decode(&text[..76]).unwrap();
        let word = |k: usize| u64::from_le_bytes(header[8 * k..8 * k + 8].try_into().unwrap());
        assert_eq!((word(0), word(1), word(2)), (4, BLOCK_BYTES as u64, 100));
        let data = engine.decode(&text[76..]).unwrap();
        let sizes: Vec<usize> = (3..7).map(|k| word(k) as usize).collect();
        assert_eq!(sizes.iter().sum::<usize>(), data.len());
        // Each block inflates on its own to its slice of the input.
        let mut at = 0;
        for (k, size) in sizes.iter().enumerate() {
            let mut block = Vec::new();
            std::io::Read::read_to_end(
                &mut flate2::read::ZlibDecoder::new(&data[at..at + size]),
                &mut block,
            )
            .unwrap_or_else(|e| panic!("block {k}: {e}"));
            let expected = &bytes[k * BLOCK_BYTES..((k + 1) * BLOCK_BYTES).min(bytes.len())];
            assert_eq!(block, expected, "block {k}");
            at += size;
        }
    }
}
