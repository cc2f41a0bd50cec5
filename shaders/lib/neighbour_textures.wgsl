#import neighbour_texture_width
// The sorted particles as the neighbour loops gather them (src/sim/data.rs `NeighbourTextures`):
// one rgba32float texel per particle, NEIGHBOUR_TEXTURE_WIDTH (a power of two, from the
// composer) texels a row. neighbour_textures.wgsl writes the positions and velocities after the
// sort, density the density and pressure.

fn neighbour_texel(j: u32) -> vec2<u32> {
    return vec2<u32>(j & (NEIGHBOUR_TEXTURE_WIDTH - 1u), j / NEIGHBOUR_TEXTURE_WIDTH);
}
