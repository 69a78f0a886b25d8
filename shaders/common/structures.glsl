// The structures of cone, distance and maxmip (app/gl/renderer.cpp binds them only for those
// techniques; an unused sampler reads nothing). All fetched with an explicit LOD.
layout(binding = 3) uniform sampler2D uMaxPyramid;   // R32F, level k = pyramid level k, texelFetch
layout(binding = 4) uniform sampler2D uConeMap;      // R32F, one ratio per patch cell, texelFetch
layout(binding = 5) uniform sampler3D uDistanceMap;  // R32F, trilinear, wrap u,v as the map, clamp w
float texelAt(ivec2 texel) {
    plabFetchCount += 1;
    return texelFetch(uHeightMap, texel, 0).r;
}
float maxAt(int level, ivec2 node) {
    plabFetchCount += 1;
    return texelFetch(uMaxPyramid, node, level).r;
}
float coneAt(ivec2 cell) {
    plabFetchCount += 1;
    return texelFetch(uConeMap, cell, 0).r;
}
float distanceAt(vec3 uvw) {
    plabFetchCount += 1;
    return textureLod(uDistanceMap, uvw, 0.0f).r;
}
