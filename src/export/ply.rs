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

pub fn particles_to_ply(particles: &[Particle]) -> Ply<DefaultElement> {
    let mut ply = Ply::<DefaultElement>::new();
    ply.header.encoding = Encoding::BinaryLittleEndian;
    ply.header.comments.push("wgsph particle state".to_string());
    let mut vertex = ElementDef::new("vertex".to_string());
    for (name, ty) in PLY_PROPERTIES {
        vertex
            .properties
            .add(PropertyDef::new(name.to_string(), PropertyType::Scalar(ty)));
    }
    ply.header.elements.add(vertex);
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

pub fn write_ply(path: &Path, particles: &[Particle]) -> Result<PathBuf> {
    let mut ply = particles_to_ply(particles);
    write_atomically(path, |w| {
        Writer::new()
            .write_ply(w, &mut ply)
            .map(|_| ())
            .map_err(|e| io_error(path, e))
    })
}
