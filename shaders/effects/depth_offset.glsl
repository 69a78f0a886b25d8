// Effect `depth_offset` (core/effects.h bit 3): gl_FragDepth from the hit's depth along the view
// ray. The hit lies z = s (h(uv) - r) texture units off the polygon; the point of the eye ray at that
// height is P + z / E.z * M E, where M = [dP/du, dP/dv, n sqrt(|dP/du| |dP/dv|)] maps texture
// space to world (docs/design.md), and M E is parallel to the direction toward the eye. z <= 0 (r = 1)
// only moves away from the eye, z >= 0 (r = 0) only toward it: gl_FragDepth is declared below
// with the matching conservative layout (PLAB_DEPTH_LAYOUT), and the result is clamped to the
// polygon's own depth on the side the layout promises, so rounding cannot break the promise.
// Guarded by its own #if (not at the #include) so the #line marker after the #include stays live.
#if PLAB_EFFECT_DEPTH_OFFSET
// The conservative layout the reference plane allows (core/effects.h depthLayoutFor).
layout(PLAB_DEPTH_LAYOUT) out float gl_FragDepth;
uniform mat4 uViewProjection;  // the vertex stage's

float plabDepthOffset(vec2 uv, vec3 E, vec3 dPdu, vec3 dPdv, vec3 normal, vec3 worldPos, TechniqueParams p) {
    float polygonDepth = gl_FragCoord.z;
    if (!(E.z >= PLAB_MIN_EZ)) return polygonDepth;
    float z = p.heightScale * (heightAt(uv) - p.referencePlane);
    float lu = length(dPdu), lv = length(dPdv);
    vec3 toEye = dPdu * E.x + dPdv * E.y + normalize(normal) * (sqrt(lu * lv) * E.z);
    vec4 clip = uViewProjection * vec4(worldPos + toEye * (z / E.z), 1.0f);
    if (!(clip.w > 0.0f)) return polygonDepth;  // behind the eye: keep the polygon's
    float depth = clamp(0.5f * (clip.z / clip.w) + 0.5f, 0.0f, 1.0f);  // glDepthRange(0, 1)
    if (z < 0.0f) depth = max(depth, polygonDepth);
    if (z > 0.0f) depth = min(depth, polygonDepth);
    if (z == 0.0f) depth = polygonDepth;
    return depth;
}
#endif
