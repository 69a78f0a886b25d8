// One entry point for every technique. In GLSL `technique` is the variant's compile-time constant
// (PLAB_TECHNIQUE), so the branches fold away; the C++ twin passes it at run time.
#include "techniques/common.glsl"
#include "techniques/parallax.glsl"
#include "techniques/march.glsl"
#include "techniques/cone.glsl"
#include "techniques/distance.glsl"
#include "techniques/maxmip.glsl"

vec2 plabRunTechnique(int technique, vec2 To, vec3 eye, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    vec3 E = plabNormalizeEye(eye);
    if (technique == PLAB_TECH_PARALLAX) return plabParallax(To, E, p, steps);
    if (technique == PLAB_TECH_OFFSET_LIMITED) return plabOffsetLimited(To, E, p, steps);
    if (technique == PLAB_TECH_STEEP) return plabSteep(To, E, p, steps);
    if (technique == PLAB_TECH_POM) return plabPom(To, E, p, steps);
    if (technique == PLAB_TECH_RELIEF) return plabRelief(To, E, p, steps);
    if (technique == PLAB_TECH_SECANT) return plabSecant(To, E, p, steps);
    if (technique == PLAB_TECH_CONE) return plabCone(To, E, p, steps);
    if (technique == PLAB_TECH_DISTANCE) return plabDistance(To, E, p, steps);
    if (technique == PLAB_TECH_MAXMIP) return plabMaxmip(To, E, p, steps);
    return plabFlat(To);
}
