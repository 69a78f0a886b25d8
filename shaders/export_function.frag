// `plab export --function` (app/gl/shader_export.h exportFunction): the variant's technique as one
// function for an engine's own material, from the same technique source the renderer and the CPU
// twin run. The exporter expands this file with the variant's defines and the parameter block baked
// in as a constant, then keeps everything above the host section below.
//   vec2 plabShiftedUv(vec2 To, vec3 E, vec4 footprint)            the shifted uv
//   ... plabShiftedUv(..., out float hitHeight)                      with depth_offset: also the
//       hit's height z = s (h(uv) - r) above the polygon, texture units (docs/design.md "Units and spaces")
// To: the interpolated uv. E: the texture-space vector toward the eye (plabToTextureSpace from the
// world-space dP/du, dP/dv, normal and direction to the eye; any length, it is normalised).
// footprint: (dFdx(To), dFdy(To)), taken by the caller in uniform control flow; only the footprint
// limits (layers_per_px, maxmip_lod_px, filter_reads) read it; vec4(0) turns them off.
#include "common/glsl_prelude.glsl"
#include "common/heightfield.glsl"
#include "common/texture_space.glsl"

#include "common/params_block.glsl"
#include "common/structures.glsl"
#include "techniques/dispatch.glsl"

#ifndef PLAB_EXPORT_HOST
#define PLAB_EXPORT_HOST 0
#endif

#if PLAB_EFFECT_DEPTH_OFFSET
vec2 plabShiftedUv(vec2 To, vec3 E, vec4 footprint, out float hitHeight) {
#else
vec2 plabShiftedUv(vec2 To, vec3 E, vec4 footprint) {
#endif
    int steps = 0;
    bool capReached = false;
    vec2 uv = plabRunTechnique(PLAB_TECHNIQUE, To, E, footprint, uParams, steps, capReached);
#if PLAB_EFFECT_DEPTH_OFFSET
    plabHeightLod = 0.0f;  // h(uv) of the level-0 map, also under filter_reads
    hitHeight = uParams.heightScale * (heightAt(uv) - uParams.referencePlane);
#endif
    return uv;
}

#if PLAB_EXPORT_HOST
// The host the SPIR-V formats compile the function in (SPIR-V has no free function): the exporter
// removes this entry point, and what SPIRV-Cross made of these stage variables, from the
// translation. It calls plabToTextureSpace too, so the translation keeps it for the caller.
layout(location = 0) in vec2 plabHostUv;
layout(location = 1) in vec3 plabHostDpdu;
layout(location = 2) in vec3 plabHostDpdv;
layout(location = 3) in vec3 plabHostNormal;
layout(location = 4) in vec3 plabHostToEye;
layout(location = 0) out vec4 plabHostOut;
void main() {
    vec4 footprint = vec4(dFdx(plabHostUv), dFdy(plabHostUv));
    vec3 E = plabToTextureSpace(plabHostDpdu, plabHostDpdv, plabHostNormal, plabHostToEye);
#if PLAB_EFFECT_DEPTH_OFFSET
    float hitHeight = 0.0f;
    plabHostOut = vec4(plabShiftedUv(plabHostUv, E, footprint, hitHeight), hitHeight, 1.0f);
#else
    plabHostOut = vec4(plabShiftedUv(plabHostUv, E, footprint), 0.0f, 1.0f);
#endif
}
#endif
