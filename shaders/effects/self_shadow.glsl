// Effect `self_shadow` (core/effects.h bit 1): soft self-shadowing after Tatarchuk 2006 ("Dynamic
// parallax occlusion mapping with approximate soft shadows", I3D '06, sec. 4.2): from the hit
// (uv, h(uv)) walk the light ray up through the slab and keep the deepest penetration of the relief
// above it, weighted by closeness to the hit (her weights fall off with the sample's distance),
// as a shadow factor in [0, 1]. Heights are in map units h (the slab is h in [0, 1]): the ray rises
// from h0 to 1 while moving s (1 - h0) L.xy / L.z in uv. Hard cap: PLAB_SHADOW_STEPS_CAP samples
// (core/effects.h kShadowStepsCap). Its fetches are not counted in the technique's steps.
// Guarded by its own #if (not at the #include) so the #line marker after the #include stays live.
#if PLAB_EFFECT_SELF_SHADOW
#define PLAB_SHADOW_STEPS_CAP 64
// A light this close to the horizon is marched as if at L.z = 0.05: the walk stays within
// 20 s uv units instead of growing without bound.
#define PLAB_SHADOW_MIN_LZ 0.05f
uniform int uShadowSteps;        // samples, clamped to [1, PLAB_SHADOW_STEPS_CAP]
uniform float uShadowSoftening;  // penetration (height units) times this = full shadow

// 1 = lit, 0 = fully shadowed.
float plabSelfShadow(vec2 uv, vec3 L, TechniqueParams p) {
    float s = p.heightScale;
    float h0 = heightAt(uv);
    if (!(s > 0.0f) || !(L.z > 0.0f) || h0 >= 1.0f) return 1.0f;
    int n = clamp(uShadowSteps, 1, PLAB_SHADOW_STEPS_CAP);
    vec2 reach = (1.0f - h0) * s * vec2(L.x, L.y) / max(L.z, PLAB_SHADOW_MIN_LZ);
    float occlusion = 0.0f;
    for (int i = 0; i < PLAB_SHADOW_STEPS_CAP; ++i) {
        if (i >= n) break;
        float k = (float(i) + 0.5f) / float(n);  // fraction of the way to the slab's top
        float rayH = h0 + k * (1.0f - h0);
        float above = heightAt(uv + k * reach) - rayH;
        occlusion = max(occlusion, above * (1.0f - k));
    }
    return 1.0f - clamp(occlusion * uShadowSoftening, 0.0f, 1.0f);
}
#endif
