// The one entry point for every technique, on the GPU and in the CPU twin alike: it normalises E
// (plabNormalizeEye) before any technique sees it. In GLSL `technique` is the variant's
// compile-time constant (PLAB_TECHNIQUE) and the preprocessor keeps only its branch, so no other
// technique is called (nor reaches SPIR-V, whose compiler does not fold constant branches: plab
// export --function holds the variant's technique and textures alone); the C++ twin defines no
// PLAB_TECHNIQUE, keeps every branch and passes `technique` at run time. `capReached`: maxmip ran out of its work cap before the hit (uv: the last point
// known to lie above the relief); false for every other technique. `footprint`: the pixel's
// (dFdx(To), dFdy(To)), uv per pixel (techniques/common.glsl plabScreenLength), which only the
// footprint limits read (TechniqueParams::layersPerPx, maxmipLodPx); zero where it is unknown.
#include "techniques/common.glsl"
#include "techniques/parallax.glsl"
#include "techniques/march.glsl"
#include "techniques/cone.glsl"
#include "techniques/patch.glsl"
#include "techniques/distance.glsl"
#include "techniques/maxmip.glsl"

vec2 plabRunTechnique(int technique, vec2 To, vec3 eye, vec4 footprint, TechniqueParams p, PLAB_OUT(int) steps,
                      PLAB_OUT(bool) capReached) {
    steps = 0;
    capReached = false;
    plabFetchCount = 0;
    plabIterationCount = 0;
    plabHeightLod = plabFootprintLod(footprint, p);
    vec3 E = plabNormalizeEye(eye);
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_PARALLAX
    if (technique == PLAB_TECH_PARALLAX) return plabParallax(To, E, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_OFFSET_LIMITED
    if (technique == PLAB_TECH_OFFSET_LIMITED) return plabOffsetLimited(To, E, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_STEEP
    if (technique == PLAB_TECH_STEEP) return plabSteep(To, E, footprint, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_POM
    if (technique == PLAB_TECH_POM) return plabPom(To, E, footprint, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_RELIEF
    if (technique == PLAB_TECH_RELIEF) return plabRelief(To, E, footprint, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_SECANT
    if (technique == PLAB_TECH_SECANT) return plabSecant(To, E, footprint, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_CONE
    if (technique == PLAB_TECH_CONE) return plabCone(To, E, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_DISTANCE
    if (technique == PLAB_TECH_DISTANCE) return plabDistance(To, E, p, steps);
#endif
#if !defined(PLAB_TECHNIQUE) || PLAB_TECHNIQUE == PLAB_TECH_MAXMIP
    if (technique == PLAB_TECH_MAXMIP) return plabMaxmipTrace(To, E, footprint, p, steps, capReached);
#endif
    return plabFlat(To);
}
