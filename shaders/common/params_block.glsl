// The technique parameters as one std140 uniform block at file scope. Its one member is the struct
// of techniques/params.glsl, so the block's layout is that struct's, which the C++ side compiles
// too (app/core/technique_params.h; the renderer uploads plab::techniqueParams into a buffer bound
// at kTechniqueParamsBinding = 0, which a GL test checks against this binding).
#include "techniques/params.glsl"

layout(std140, binding = 0) uniform TechniqueParamsBlock {
    TechniqueParams uParams;
};
