// The stability grid on the GPU (Renderer::evaluateCases, tests/gl/stability_gpu_test.cpp): each
// fragment reads one case (To, E) from an RGBA32F texture and runs the variant's technique with
// the same uniforms, textures and shared source as parallax.frag, writing (uv, steps).
#include "common/glsl_prelude.glsl"
#include "common/heightfield.glsl"
#include "common/params_block.glsl"
#include "common/structures.glsl"
#include "techniques/dispatch.glsl"

layout(binding = 6) uniform sampler2D uCases;  // (To.x, To.y) in .xy of row 0, E in row 1, the footprint in row 2

layout(location = 0) out vec4 oResult;

void main() {
    int k = int(gl_FragCoord.x);
    vec4 to = texelFetch(uCases, ivec2(k, 0), 0);
    vec4 eye = texelFetch(uCases, ivec2(k, 1), 0);
    vec4 footprint = texelFetch(uCases, ivec2(k, 2), 0);
    int steps = 0;
    bool capReached = false;
    vec2 uv = plabRunTechnique(PLAB_TECHNIQUE, vec2(to.x, to.y), vec3(eye.x, eye.y, eye.z), footprint, uParams, steps, capReached);
    oResult = vec4(uv, float(steps), float(plabFetchCount));
}
