//! Binary little-endian PLY: one vertex per particle with x, y, z and the same properties as the
//! VTK export (id as uint, the rest float), ordered by id.

use std::path::{Path, PathBuf};

use ply_rs_bw::ply::{
    Addable, DefaultElement, ElementDef, Encoding, Ply, Property, PropertyDef, PropertyType,
    ScalarType,
};
use ply_rs_bw::writer::Writer;

use crate::error::Result;
use crate::export::atomic::io_error;
use crate::export::{by_id, write_atomically};
use crate::sim::params::Particle;

/// Per-vertex properties in file order, with their PLY scalar types.
pub const PLY_PROPERTIES: [(&str, ScalarType); 10] = [
    ("x", ScalarType::Float),
    ("y", ScalarType::Float),
    ("z", ScalarType::Float),
    ("id", ScalarType::UInt),
    ("vx", ScalarType::Float),
    ("vy", ScalarType::Float),
    ("vz", ScalarType::Float),
    ("speed", ScalarType::Float),
    ("density", ScalarType::Float),
    ("pressure", ScalarType::Float),
];

/// The header of a file of `count` particles.
fn header(count: usize) -> Ply<DefaultElement> {
    let mut ply = Ply::<DefaultElement>::new();
    ply.header.encoding = Encoding::BinaryLittleEndian;
    ply.header.comments.push("wgsph particle state".to_string());
    let mut vertex = ElementDef::new("vertex".to_string());
    vertex.count = count;
    for (name, ty) in PLY_PROPERTIES {
        vertex
            .properties
            .add(PropertyDef::new(name.to_string(), PropertyType::Scalar(ty)));
    }
    ply.header.elements.add(vertex);
    ply
}

/// The particles as ply-rs models them: the reference the fast writer is tested against.
pub fn particles_to_ply(particles: &[Particle]) -> Ply<DefaultElement> {
    let mut ply = header(particles.len());
    let rows = by_id(particles)
        .iter()
        .map(|p| {
            let values = [
                Property::Float(p.position[0]),
                Property::Float(p.position[1]),
                Property::Float(p.position[2]),
                Property::UInt(p.id),
                Property::Float(p.velocity[0]),
                Property::Float(p.velocity[1]),
                Property::Float(p.velocity[2]),
                Property::Float(p.speed()),
                Property::Float(p.density),
                Property::Float(p.pressure),
            ];
            let mut row = DefaultElement::new();
            for ((name, _), value) in PLY_PROPERTIES.iter().zip(values) {
                row.insert(name.to_string(), value);
            }
            row
        })
        .collect();
    ply.payload.insert("vertex".to_string(), rows);
    ply
}

/// The file's bytes: ply-rs's header, then each particle's ten little-endian values packed as
/// the header declares them (ply-rs writes the same bytes through a map per vertex, an order
/// of magnitude slower).
pub fn ply_bytes(particles: &[Particle]) -> Result<Vec<u8>, std::io::Error> {
    let mut out = Vec::with_capacity(512 + particles.len() * 40);
    Writer::<DefaultElement>::new().write_header(&mut out, &header(particles.len()).header)?;
    for p in by_id(particles) {
        let floats_before_id = [p.position[0], p.position[1], p.position[2]];
        for v in floats_before_id {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&p.id.to_le_bytes());
        for v in [
            p.velocity[0],
            p.velocity[1],
            p.velocity[2],
            p.speed(),
            p.density,
            p.pressure,
        ] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    Ok(out)
}

pub fn write_ply(path: &Path, particles: &[Particle]) -> Result<PathBuf> {
    let bytes = ply_bytes(particles).map_err(|e| io_error(path, e))?;
    write_atomically(path, |w| {
        use std::io::Write;
        w.write_all(&bytes).map_err(|e| io_error(path, e))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_packed_writer_writes_the_bytes_ply_rs_writes() {
        let particles: Vec<Particle> = (0..50u32)
            .rev()
            .map(|i| {
                let f = i as f32;
                let mut p: Particle = bytemuck::Zeroable::zeroed();
                p.position = [f * 0.1, -f, 1.0 / (f + 1.0)];
                p.velocity = [f.sin(), f.cos(), -0.5 * f];
                p.density = 1000.0 + f;
                p.pressure = f * f;
                p.id = i;
                p
            })
            .collect();
        let mut reference = Vec::new();
        Writer::new()
            .write_ply(&mut reference, &mut particles_to_ply(&particles))
            .unwrap();
        assert_eq!(ply_bytes(&particles).unwrap(), reference);
    }
}
