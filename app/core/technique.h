// The parallax techniques by name, their settings, and their CPU twins. The twins run the very
// GLSL source in shaders/techniques/ (compiled as C++ over GLM, see technique.cpp), so the
// algorithm exists once; tests/gl check GPU and CPU agree pixel for pixel.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/heightmap.h"

namespace plab {

// Values match PLAB_TECH_* in shaders/techniques/common.glsl (checked by a test).
enum class TechniqueKind : int { Flat = 0, Parallax, OffsetLimited, Steep, Pom, Relief, Secant };
inline constexpr int kTechniqueCount = 7;

const char* techniqueName(TechniqueKind kind);
std::optional<TechniqueKind> techniqueFromName(std::string_view name);
// "flat, parallax, ..." for messages and help.
std::string_view techniqueNameList();

struct TechniqueSettings {
    TechniqueKind kind = TechniqueKind::Pom;
    float heightScale = 0.05f;    // s, uv units; kHeightScaleRange
    float referencePlane = 1.0f;  // r; kReferencePlaneRange
    int minSteps = 8;
    int maxSteps = 32;
    int refineSteps = 6;

    // Every field clamped to its documented range (core/limits.h); NaN becomes the default.
    TechniqueSettings sanitized() const;
};

struct TechniqueResult {
    glm::vec2 uv{0.0f};
    int steps = 0;                   // height fetches made
    std::vector<glm::vec3> samples;  // ray position (u, v, z) at each fetch, when recorded
};

// The CPU twin: runs `settings.sanitized()` at fragment To with texture-space eye vector E
// (unit, toward the eye), bilinear height fetches mirroring GL's (float, LOD 0, wrap as given).
TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, bool recordSamples = false);

// GL-style bilinear fetch in float (what the twin and the GPU use; HeightMap::sample is the
// double-precision reference).
float sampleBilinearF(const HeightMap& map, Wrap wrap, glm::vec2 uv);

// Upper bound on steps (height fetches) a technique may make with these settings.
int stepCap(const TechniqueSettings& settings);

}  // namespace plab
