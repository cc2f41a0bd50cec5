#import lib/neighbour_textures
// The sorted positions as the neighbour loops gather them: the first neighbour texture, written
// after the sort (neighbour_textures.wgsl); no particle moves again until integrate, so density,
// the walls' pressure, the gradient correction, the surface normals, forces and DFSPH's factor,
// solves and walls all read it. Composed after lib/neighbour_textures.wgsl.

@group(0) @binding(SLOT_NEIGHBOUR_POSITIONS) var neighbour_positions: texture_2d<f32>;

fn neighbour_position(j: u32) -> vec3<f32> {
    return textureLoad(neighbour_positions, neighbour_texel(j), 0).xyz;
}
