// Mesh fragment stage: forms the texture-space eye vector, runs the variant's technique (the same
// source the CPU twin runs), shades, and writes the debug targets the tests and probe read:
//   0: colour, sRGB-encoded RGBA8    1: (uv.x, uv.y, To.x, To.y) RGBA32F    2: (E, steps) RGBA32F
// Variant defines (app/core/variant.h): PLAB_TECHNIQUE, PLAB_EFFECT_LIGHTING.
// Texture units: 0 height, 1 albedo, 2 height gradient, 3 max pyramid, 4 cone map, 5 distance volume.
#include "common/glsl_prelude.glsl"
#include "common/heightfield.glsl"
#include "common/texture_space.glsl"

#include "common/structures.glsl"
#include "techniques/dispatch.glsl"

layout(binding = 1) uniform sampler2D uAlbedo;
layout(binding = 2) uniform sampler2D uHeightGradient;  // dh/du, dh/dv per uv unit

uniform TechniqueParams uParams;
uniform vec3 uEyePosition;     // world
uniform vec3 uViewToEye;       // world, unit: used when uOrthographic
uniform bool uOrthographic;
uniform vec3 uLightDirection;  // world, unit, toward the light
uniform vec3 uLightColor;
uniform float uAmbient;

in vec3 vWorldPos;
in vec3 vNormal;
in vec2 vUv;
in vec3 vDpdu;
in vec3 vDpdv;

layout(location = 0) out vec4 oColor;
layout(location = 1) out vec4 oUvTo;
layout(location = 2) out vec4 oEyeSteps;

vec3 plabLinearToSrgb(vec3 c) {
    c = clamp(c, 0.0f, 1.0f);
    return mix(c * 12.92f, 1.055f * pow(c, vec3(1.0f / 2.4f)) - 0.055f, step(vec3(0.0031308f), c));
}

void main() {
    vec3 toEye = uOrthographic ? uViewToEye : normalize(uEyePosition - vWorldPos);
    vec3 E = plabToTextureSpace(vDpdu, vDpdv, vNormal, toEye);
    int steps = 0;
    vec2 uv = plabRunTechnique(PLAB_TECHNIQUE, vUv, E, uParams, steps);

    // Albedo with the gradients of the interpolated uv: the parallax offset is smooth almost
    // everywhere, and differentiating the marched uv would blur at every silhouette of the relief.
    vec3 albedo = textureGrad(uAlbedo, uv, dFdx(vUv), dFdy(vUv)).rgb;
    vec3 color = albedo;
#if PLAB_EFFECT_LIGHTING
    vec2 g = textureLod(uHeightGradient, uv, 0.0f).rg;
    vec3 n = normalize(vec3(-uParams.heightScale * g.x, -uParams.heightScale * g.y, 1.0f));
    vec3 L = plabToTextureSpace(vDpdu, vDpdv, vNormal, uLightDirection);
    vec3 H = L + E;
    H = dot(H, H) > 0.0f ? normalize(H) : n;  // L == -E: no half vector
    float diffuse = max(dot(n, L), 0.0f);
    float specular = (diffuse > 0.0f) ? pow(max(dot(n, H), 0.0f), 48.0f) * 0.25f : 0.0f;
    color = albedo * (uAmbient + diffuse * uLightColor) + specular * uLightColor;
#endif
    oColor = vec4(plabLinearToSrgb(color), 1.0f);
    oUvTo = vec4(uv, vUv);
    oEyeSteps = vec4(E, float(steps));
}
