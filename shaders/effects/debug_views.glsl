// The debug views (core/effects.h DebugView; one per variant: PLAB_DEBUG_VIEW 1 steps, 2 uv, 3 eye).
// They replace the colour with raw values (no sRGB encoding): steps as a black-red-yellow-white
// ramp over [0, stepCap] (the technique table's step cap for these settings, what the editor's
// steps heat map spans too), fract(uv) as red/green, E as 0.5 E + 0.5. There is no error
// view: error is against the exact hit B, which only the CPU has (core/heat_map.h draws it).
// Guarded by its own #if (not at the #include) so the #line marker after the #include stays live.
#if PLAB_DEBUG_VIEW != 0
#define PLAB_DEBUG_STEPS 1
#define PLAB_DEBUG_UV 2
#define PLAB_DEBUG_EYE 3

vec3 plabDebugColor(int view, vec2 uv, vec3 E, int steps, TechniqueParams p) {
    if (view == PLAB_DEBUG_STEPS) {
        float t = clamp(float(steps) / float(max(p.stepCap, 1)), 0.0f, 1.0f);
        return clamp(vec3(3.0f * t, 3.0f * t - 1.0f, 3.0f * t - 2.0f), 0.0f, 1.0f);
    }
    if (view == PLAB_DEBUG_UV) return vec3(fract(uv), 0.0f);
    return 0.5f * E + 0.5f;
}
#endif
