//! The binding registry: every buffer and texture a compute pass of the step can bind, one row
//! each with its slot (its place in the list) and the type WGSL declares it with. A WGSL
//! declaration names its slot (`@binding(SLOT_SORTED)`), the composer puts the constants below
//! in front of every compute shader, a pass reads which slots its composed shader uses with
//! naga (`passes::kernel`), and `SimData::resource` says which buffer each slot is. A buffer
//! therefore has one number and one name everywhere, two buffers never share one, and a new
//! buffer is one row here and one arm there.

/// The binding registry's rows: each slot's name (its number is its place in this list) and
/// the type every WGSL declaration of it has (tests/shaders.rs holds each shader to it).
macro_rules! slots {
    ($($(#[doc = $doc:literal])* $name:ident: $ty:literal,)*) => {
        /// A binding slot of the step's compute shaders (bind group 0).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Slot {
            $($(#[doc = $doc])* $name,)*
        }

        impl Slot {
            /// Every slot, in binding order.
            pub const ALL: &'static [Slot] = &[$(Slot::$name),*];

            /// The type of the binding as WGSL declares it (an atomic counts as its scalar, a
            /// texture one pass writes and the next samples as one texture).
            pub fn wgsl_type(self) -> &'static str {
                match self {
                    $(Slot::$name => $ty,)*
                }
            }
        }
    };
}

slots! {
    /// The scene's `SimParams` (uniform).
    Params: "SimParams",
    /// The particles in cell order, as the neighbour passes read and write them.
    Sorted: "array<Particle>",
    /// The particles as integrate writes them, before the next sort.
    Particles: "array<Particle>",
    CellStart: "array<u32>",
    CellCount: "array<u32>",
    /// Each particle's cell and its rank within it (the counting sort's keys).
    ParticleCell: "array<u32>",
    ParticleRank: "array<u32>",
    Acceleration: "array<vec4<f32>>",
    /// The adaptive clock (its step and time) and the per-step statistics it reads.
    Clock: "Clock",
    StepStats: "array<u32>",
    Obstacles: "array<vec4<f32>>",
    GuardEvents: "GuardLog",
    WatchdogReport: "Report",
    /// The boundary samples (Akinci or dummy wall particles) and their own grid.
    BoundaryCellStart: "array<u32>",
    BoundaryCellCount: "array<u32>",
    BoundarySamples: "array<vec4<f32>>",
    /// Each dummy wall particle's pressure, density and velocity.
    WallState: "array<WallState>",
    /// Surface tension's colour-field normals.
    SurfaceNormals: "array<vec4<f32>>",
    /// The gradient correction matrices.
    GradientCorrection: "array<mat3x3<f32>>",
    /// DFSPH: its settings (uniform), iteration log, factors, stiffness and indirect dispatch.
    DfsphSettings: "DfsphSettings",
    DfsphLog: "DfsphLog",
    DfsphFactor: "array<f32>",
    DfsphKappa: "array<vec2<f32>>",
    DfsphDispatch: "array<u32>",
    /// DFSPH: each particle's static boundary gradients (force, density), computed with its
    /// factor and read by every iteration of the step's solves.
    DfsphStaticGradients: "array<vec4<f32>>",
    /// DFSPH: each wall particle's share, density, factor and stiffness (walls with their own
    /// pressure).
    DfsphWalls: "array<vec4<f32>>",
    /// DFSPH walls with their own pressure: each wall particle's fluid neighbours within the
    /// kernel radius (up to `STEP_NEIGHBOUR_CAPACITY` sorted indices; their count is in
    /// `DfsphWalls`), and each fluid particle's wall neighbours (their count, then up to as many
    /// sample indices), listed once a step for the solves' iterations.
    DfsphWallFluid: "array<u32>",
    DfsphFluidWalls: "array<u32>",
    /// Each particle's fluid neighbours within the kernel radius (their count, and up to
    /// `STEP_NEIGHBOUR_CAPACITY` sorted indices), listed by density for the passes after it.
    StepNeighbourCount: "array<u32>",
    StepNeighbours: "array<u32>",
    /// One level of the prefix sum: its uniform, the values it scans, their prefix, its block
    /// totals and the block offsets added back.
    ScanLevel: "ScanParams",
    ScanValues: "array<u32>",
    ScanPrefix: "array<u32>",
    ScanBlockSums: "array<u32>",
    ScanBlockOffsets: "array<u32>",
    /// The diagnostic neighbour lists.
    NeighbourCount: "array<u32>",
    NeighbourIds: "array<u32>",
    /// The probes' table (uniform), their sampling state and the rows they append.
    ProbeTable: "ProbeTable",
    ProbeState: "ProbeState",
    ProbeRows: "array<u32>",
    /// The sorted particles' positions, velocities and (density, pressure) as textures: what
    /// the neighbour loops gather from each neighbour (`neighbour_textures.wgsl`).
    NeighbourPositions: "texture_2d of rgba32float",
    NeighbourVelocities: "texture_2d of rgba32float",
    NeighbourPressures: "texture_2d of rgba32float",
    /// The static boundary samples as a texture (`BoundaryBuffers::sample_texels`).
    BoundarySampleTexels: "texture_2d of rgba32float",
    /// The adaptive clock again, read by the boundary's walks when an obstacle is lifted.
    LiftClock: "Clock",
}

impl Slot {
    /// The binding number: the slot's place in the list above.
    pub fn number(self) -> u32 {
        self as u32
    }

    /// The slot with binding number `number`, if any.
    pub fn from_number(number: u32) -> Option<Slot> {
        Slot::ALL.get(number as usize).copied()
    }

    /// The WGSL constant that holds the number: `SLOT_` and the name in upper snake case.
    pub fn wgsl_name(self) -> String {
        let mut name = String::from("SLOT");
        for c in format!("{self:?}").chars() {
            if c.is_ascii_uppercase() {
                name.push('_');
            }
            name.push(c.to_ascii_uppercase());
        }
        name
    }
}

impl From<Slot> for u32 {
    fn from(slot: Slot) -> u32 {
        slot.number()
    }
}

/// `const SLOT_...: u32 = N;` for every slot, put in front of every composed compute shader.
pub fn wgsl_constants() -> String {
    Slot::ALL
        .iter()
        .map(|&s| format!("const {}: u32 = {}u;\n", s.wgsl_name(), s.number()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_slot_has_its_own_number_and_name() {
        let numbers: std::collections::HashSet<u32> =
            Slot::ALL.iter().map(|s| s.number()).collect();
        let names: std::collections::HashSet<String> =
            Slot::ALL.iter().map(|s| s.wgsl_name()).collect();
        assert_eq!(numbers.len(), Slot::ALL.len());
        assert_eq!(names.len(), Slot::ALL.len());
        assert_eq!(
            Slot::BoundaryCellStart.wgsl_name(),
            "SLOT_BOUNDARY_CELL_START"
        );
        for (i, slot) in Slot::ALL.iter().enumerate() {
            assert_eq!(slot.number() as usize, i, "{slot:?}");
        }
    }
}
