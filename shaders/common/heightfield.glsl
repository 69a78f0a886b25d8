// The height map as the techniques see it: R32F, no mipmaps, bilinear, wrap set on the sampler
// (repeat or clamp-to-edge). Explicit LOD 0 everywhere: no implicit derivatives inside loops.
layout(binding = 0) uniform sampler2D uHeightMap;

float heightAt(vec2 uv) {
    plabFetchCount += 1;
    return textureLod(uHeightMap, uv, 0.0f).r;
}
