// The structures of cone, distance and maxmip (app/gl/renderer.cpp binds them only for those
// techniques; an unused sampler reads nothing). All fetched with an explicit LOD.
// The max pyramid (core/max_pyramid.h): one RG32F buffer texture (each node's max and min) holding every level row-major, one
// after another, finest first; techniques/maxmip.glsl computes each level's first texel from the
// level sizes (no table to gather lane by lane). A buffer fetch does not pick a mip level lane by
// lane, which costs llvmpipe about twice as much as a fixed-level one.
#if PLAB_STRUCTURES_2D
// The variant for targets without buffer textures or textureGather (GLSL ES 3.00, WebGL2;
// core/variant.h bit 18, chosen by plab export for glsl-es): the same flat RG32F array in a 2D
// texture PLAB_PYRAMID_ROW_TEXELS wide, texel i at (i % width, i / width), read with texelFetch;
// the patch corners with four texelFetch of the height map (still one fetch in the counts: the
// same read as the gather, of the same four texels).
#define PLAB_PYRAMID_ROW_TEXELS 2048
layout(binding = 3) uniform sampler2D uMaxPyramid;
#else
layout(binding = 3) uniform samplerBuffer uMaxPyramid;
#endif
layout(binding = 4) uniform sampler2D uConeMap;      // R32F, one ratio per patch cell, texelFetch
layout(binding = 5) uniform sampler3D uDistanceMap;  // R32F, trilinear, wrap u,v as the map, clamp w
// The four corner texels of level-0 patch cell (core/max_pyramid.h layout) in one textureGather,
// counted as one fetch: x = (i0, j1), y = (i1, j1), z = (i1, j0), w = (i0, j0) (the GL order), with
// i0, i1 and j0, j1 the cell's corner indices (cellCorners). The gather point sits halfway between
// texel centres i0 and i1 (repeat: cell c + 1 texels in; clamp: c texels in, the sampler's
// clamp-to-edge giving the outer cells' repeated corner), so rounding cannot move it to a neighbour.
vec4 patchCornersAt(ivec2 cell, bool repeat) {
    plabFetchCount += 1;
#if PLAB_STRUCTURES_2D
    // The corner indices of core/max_pyramid.h cellCorners: repeat c and c + 1 (mod n), clamp
    // c - 1 and c clamped to the map.
    ivec2 n = textureSize(uHeightMap, 0);
    ivec2 i0 = repeat ? cell : max(cell - 1, ivec2(0));
    ivec2 i1 = repeat ? ivec2(cell.x + 1 == n.x ? 0 : cell.x + 1, cell.y + 1 == n.y ? 0 : cell.y + 1)
                      : min(cell, n - 1);
    return vec4(texelFetch(uHeightMap, ivec2(i0.x, i1.y), 0).r, texelFetch(uHeightMap, i1, 0).r,
                texelFetch(uHeightMap, ivec2(i1.x, i0.y), 0).r, texelFetch(uHeightMap, i0, 0).r);
#else
    vec2 size = vec2(textureSize(uHeightMap, 0));
    vec2 at = (vec2(cell) + (repeat ? 1.0f : 0.0f)) / size;
    return textureGather(uHeightMap, at, 0);
#endif
}
vec2 maxMinAt(int level, int index) {
    plabFetchCount += 1;
#if PLAB_STRUCTURES_2D
    return texelFetch(uMaxPyramid, ivec2(index % PLAB_PYRAMID_ROW_TEXELS, index / PLAB_PYRAMID_ROW_TEXELS), 0).rg;
#else
    return texelFetch(uMaxPyramid, index).rg;
#endif
}
float coneAt(ivec2 cell) {
    plabFetchCount += 1;
    return texelFetch(uConeMap, cell, 0).r;
}
float distanceAt(vec3 uvw) {
    plabFetchCount += 1;
    return textureLod(uDistanceMap, uvw, 0.0f).r;
}
