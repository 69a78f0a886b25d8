// Effect `lod_fade` (core/effects.h bit 4): fade to `flat` beyond a mip level, as Tatarchuk's POM
// sample does (ATI ParallaxOcclusionMapping, 2006: the level from ddx/ddy of uv in texels, full
// effect below the threshold, a blend over one level, plain texturing beyond). Returns the fade
// weight toward To in [0, 1]; must run in uniform control flow (derivatives).
// Guarded by its own #if (not at the #include) so the #line marker after the #include stays live.
#if PLAB_EFFECT_LOD_FADE
uniform float uLodFadeStart;  // mip level where the fade begins (core/effects.h kLodFadeStartMip)

float plabLodFade(vec2 To, TechniqueParams p) {
    vec2 size = vec2(float(p.mapWidth), float(p.mapHeight));
    vec2 dx = dFdx(To * size), dy = dFdy(To * size);
    float lod = 0.5f * log2(max(max(dot(dx, dx), dot(dy, dy)), 1e-20f));
    return clamp(lod - uLodFadeStart, 0.0f, 1.0f);
}
#endif
