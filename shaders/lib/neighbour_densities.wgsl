#import lib/neighbour_positions
// Each sorted particle's (density, pressure) as density wrote it this step, for the passes after
// it that gather them (the walls' pressure, the gradient correction, the surface normals,
// forces). Composed after lib/neighbour_textures.wgsl.

@group(0) @binding(SLOT_NEIGHBOUR_PRESSURES) var neighbour_pressures: texture_2d<f32>;

fn neighbour_density(j: u32) -> f32 {
    return textureLoad(neighbour_pressures, neighbour_texel(j), 0).x;
}
