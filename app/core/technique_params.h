// The techniques' parameter block in C++: shaders/techniques/params.glsl compiled over GLM, the
// same struct GLSL reads from its std140 uniform block (common/params_block.glsl). One function
// fills it, for the CPU twin and the renderer alike. Only the struct's source is included here:
// the GLSL's #defines stay in technique.cpp, the twin's translation unit.
#pragma once

#include <cstddef>
#include <type_traits>

#include <glm/vec3.hpp>

namespace plab {
namespace glsl {
using vec3 = glm::vec3;
#include "techniques/params.glsl"
}  // namespace glsl
using glsl::TechniqueParams;

// The uniform buffer binding of TechniqueParamsBlock (`binding = 0` in common/params_block.glsl).
inline constexpr int kTechniqueParamsBinding = 0;

// std140: every scalar 4 bytes at a multiple of 4, the vec3 at a multiple of 16, the float after it
// in its last slot. tests/gl/params_block_test.cpp asks the driver for the same offsets.
static_assert(std::is_standard_layout_v<TechniqueParams>);
static_assert(sizeof(glm::vec3) == 12 && alignof(glm::vec3) == 4, "glm::vec3 must be 3 packed floats");
static_assert(offsetof(TechniqueParams, heightScale) == 0 && offsetof(TechniqueParams, referencePlane) == 4 &&
              offsetof(TechniqueParams, minSteps) == 8 && offsetof(TechniqueParams, maxSteps) == 12 &&
              offsetof(TechniqueParams, refineSteps) == 16 && offsetof(TechniqueParams, coneSteps) == 20 &&
              offsetof(TechniqueParams, distanceSteps) == 24 && offsetof(TechniqueParams, maxmipSteps) == 28 &&
              offsetof(TechniqueParams, mapWidth) == 32 && offsetof(TechniqueParams, mapHeight) == 36 &&
              offsetof(TechniqueParams, wrapRepeat) == 40 && offsetof(TechniqueParams, pyramidLevels) == 44 &&
              offsetof(TechniqueParams, distanceVoxel) == 48 && offsetof(TechniqueParams, distanceScale) == 60 &&
              offsetof(TechniqueParams, pyramidMax) == 64 && offsetof(TechniqueParams, stepCap) == 68 &&
              offsetof(TechniqueParams, layersPerPx) == 72 && offsetof(TechniqueParams, maxmipLodPx) == 76 &&
              offsetof(TechniqueParams, filterReads) == 80 && offsetof(TechniqueParams, heightLevels) == 84 &&
              offsetof(TechniqueParams, reserved2) == 92,
              "TechniqueParams is not laid out as std140");
static_assert(sizeof(TechniqueParams) == 96, "TechniqueParams is not the size of its std140 block");

}  // namespace plab
