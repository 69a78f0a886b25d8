// The height map as the techniques see it: R32F, no mipmaps, bilinear, wrap set on the sampler
// (repeat or clamp-to-edge). Explicit LOD 0 everywhere: no implicit derivatives inside loops.
// The filtered-reads variant (PLAB_FILTERED_READS, filter_reads) also has the map with its
// box-filtered mip chain (core/heightmap.h heightMipChain), read trilinearly at plabHeightLod where
// that is above 0; every other variant keeps the one level-0 fetch.
layout(binding = 0) uniform sampler2D uHeightMap;
#ifndef PLAB_FILTERED_READS
#define PLAB_FILTERED_READS 0
#endif
#if PLAB_FILTERED_READS
layout(binding = 8) uniform sampler2D uHeightMips;
#endif

float heightAt(vec2 uv) {
    plabFetchCount += 1;
#if PLAB_FILTERED_READS
    if (plabHeightLod > 0.0f) return textureLod(uHeightMips, uv, plabHeightLod).r;
#endif
    return textureLod(uHeightMap, uv, 0.0f).r;
}
