// Mesh fragment stage: forms the texture-space eye vector, runs the variant's technique (the same
// source the CPU twin runs), applies the kept effects, and writes the targets the tests and probe read:
//   0: colour, sRGB-encoded RGBA8    1: (uv.x, uv.y, To.x, To.y) RGBA32F    2: (E, steps) RGBA32F
//   3: (fetches, iterations) and 4: the footprint (dFdx(To), dFdy(To)), RGBA32F, while counted
// Variant defines (app/core/variant.h variantDefines): PLAB_TECHNIQUE, PLAB_EFFECT_* (0/1),
// PLAB_DEBUG_VIEW (0-3), PLAB_NORMAL_MAP (0/1), PLAB_DEPTH_LAYOUT. Only kept effects' code survives the preprocessor.
// Texture units: 0 height, 1 albedo, 2 height gradient, 3 max pyramid, 4 cone map, 5 distance volume,
// 6 normal map.
// Uniform block binding 0: the technique parameters (common/params_block.glsl); the rest are plain uniforms.
#include "common/glsl_prelude.glsl"
#include "common/heightfield.glsl"
#include "common/texture_space.glsl"

#include "common/params_block.glsl"
#include "common/structures.glsl"
#include "techniques/dispatch.glsl"

layout(binding = 1) uniform sampler2D uAlbedo;

uniform vec3 uEyePosition;     // world
uniform vec3 uViewToEye;       // world, unit: used when uOrthographic
uniform bool uOrthographic;

// Each effect file holds its code under its own `#if PLAB_EFFECT_*` (a skipped #include would skip
// the #line marker after it too), so a variant keeps only its effects' code.
#include "effects/lighting.glsl"
#include "effects/self_shadow.glsl"
#include "effects/silhouette_clip.glsl"
#include "effects/depth_offset.glsl"
#include "effects/lod_fade.glsl"
#include "effects/debug_views.glsl"

in vec3 vWorldPos;
in vec3 vNormal;
in vec2 vUv;
in vec3 vDpdu;
in vec3 vDpdv;

layout(location = 0) out vec4 oColor;
layout(location = 1) out vec4 oUvTo;
layout(location = 2) out vec4 oEyeSteps;
layout(location = 3) out vec4 oCost;  // fetches, iterations of the technique (attached when counted)
layout(location = 4) out vec4 oFootprint;  // the footprint the technique read (attached when counted)

vec3 plabLinearToSrgb(vec3 c) {
    c = clamp(c, 0.0f, 1.0f);
    return mix(c * 12.92f, 1.055f * pow(c, vec3(1.0f / 2.4f)) - 0.055f, step(vec3(0.0031308f), c));
}

void main() {
    // Derivatives first, in uniform control flow (a later discard or lod_fade branch breaks it).
    // Albedo uses the gradients of the interpolated uv: the parallax offset is smooth almost
    // everywhere, and differentiating the marched uv would blur at every silhouette of the relief.
    // The same derivatives are the technique's footprint (dispatch.glsl), which its footprint limits read.
    vec2 uvDx = dFdx(vUv), uvDy = dFdy(vUv);
    vec4 footprint = vec4(uvDx, uvDy);
    vec3 toEye = uOrthographic ? uViewToEye : normalize(uEyePosition - vWorldPos);
    vec3 E = plabToTextureSpace(vDpdu, vDpdv, vNormal, toEye);
    int steps = 0;
    bool capReached = false;
#if PLAB_EFFECT_LOD_FADE
    float fade = plabLodFade(vUv, uParams);
    vec2 uv = vUv;
    if (fade < 1.0f) uv = plabRunTechnique(PLAB_TECHNIQUE, vUv, E, footprint, uParams, steps, capReached);
    uv = mix(uv, vUv, fade);
#else
    vec2 uv = plabRunTechnique(PLAB_TECHNIQUE, vUv, E, footprint, uParams, steps, capReached);
#endif
    // The technique's own cost, before any effect reads the map again.
    int techniqueFetches = plabFetchCount;
    int techniqueIterations = plabIterationCount;
#if PLAB_EFFECT_SILHOUETTE_CLIP
    if (plabOutsideMap(uv)) discard;
#endif

    vec3 albedo = textureGrad(uAlbedo, uv, uvDx, uvDy).rgb;
    vec3 color = albedo;
#if PLAB_EFFECT_LIGHTING
    vec3 L = plabToTextureSpace(vDpdu, vDpdv, vNormal, uLightDirection);
    float lit = 1.0f;
#if PLAB_EFFECT_SELF_SHADOW
    lit = plabSelfShadow(uv, L, uParams);
#endif
    color = plabBlinnPhong(albedo, uv, E, L, lit, uParams);
#endif
#if PLAB_DEBUG_VIEW != 0
    oColor = vec4(plabDebugColor(PLAB_DEBUG_VIEW, uv, E, steps, uParams), 1.0f);
#else
    oColor = vec4(plabLinearToSrgb(color), 1.0f);
#endif
#if PLAB_EFFECT_DEPTH_OFFSET
    gl_FragDepth = plabDepthOffset(uv, E, vDpdu, vDpdv, vNormal, vWorldPos, uParams);
#endif
    oUvTo = vec4(uv, vUv);
    oEyeSteps = vec4(E, float(steps));
    oCost = vec4(float(techniqueFetches), float(techniqueIterations), 0.0f, 0.0f);
    oFootprint = footprint;
}
