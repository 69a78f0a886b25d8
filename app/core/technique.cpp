// CPU twins of the techniques: shaders/techniques/*.glsl compiled as C++ over GLM inside a struct
// that supplies heightAt() and sample recording. Also the technique names and settings clamps.
#include "core/technique.h"

#include <array>
#include <cmath>
#include <string>

#include <glm/glm.hpp>

#include "core/limits.h"

namespace plab {
namespace {

using namespace glm;  // the shared source is GLSL: vec2, mix, clamp, ... come from GLM

#define PLAB_OUT(T) T&
#define PLAB_INOUT(T) T&
#define PLAB_RECORD(uv, z) record(uv, z)

struct Twin {
    const HeightMap* map = nullptr;
    Wrap wrap = Wrap::Repeat;
    std::vector<vec3>* samples = nullptr;

    float heightAt(vec2 uv) const { return sampleBilinearF(*map, wrap, uv); }
    void record(vec2 uv, float z) const {
        if (samples) samples->push_back(vec3(uv.x, uv.y, z));
    }

#include "techniques/dispatch.glsl"
};

#undef PLAB_OUT
#undef PLAB_INOUT
#undef PLAB_RECORD

constexpr std::array<const char*, kTechniqueCount> kNames = {"flat",  "parallax", "offset_limited", "steep",
                                                             "pom",   "relief",   "secant"};
static_assert(PLAB_TECH_SECANT + 1 == kTechniqueCount, "technique ids out of step with common.glsl");
static_assert(PLAB_MAX_STEPS_CAP == kMaxStepsCap && PLAB_MAX_REFINE_CAP == kMaxRefineCap,
              "caps out of step with common.glsl");

}  // namespace

const char* techniqueName(TechniqueKind kind) {
    const int k = int(kind);
    return k >= 0 && k < kTechniqueCount ? kNames[size_t(k)] : "unknown";
}

std::optional<TechniqueKind> techniqueFromName(std::string_view name) {
    for (int k = 0; k < kTechniqueCount; ++k)
        if (name == kNames[size_t(k)]) return TechniqueKind(k);
    return std::nullopt;
}

std::string_view techniqueNameList() {
    static const std::string list = [] {
        std::string s;
        for (const char* n : kNames) s += (s.empty() ? "" : ", ") + std::string(n);
        return s;
    }();
    return list;
}

TechniqueSettings TechniqueSettings::sanitized() const {
    const TechniqueSettings d;
    TechniqueSettings s = *this;
    s.heightScale = float(kHeightScaleRange.clamp(heightScale, d.heightScale));
    s.referencePlane = float(kReferencePlaneRange.clamp(referencePlane, d.referencePlane));
    s.minSteps = int(kMinStepsRange.clamp(minSteps, d.minSteps));
    s.maxSteps = int(kMaxStepsRange.clamp(maxSteps, d.maxSteps));
    s.refineSteps = int(kRefineStepsRange.clamp(refineSteps, d.refineSteps));
    return s;
}

float sampleBilinearF(const HeightMap& map, Wrap wrap, glm::vec2 uv) {
    // GL 4.5 core spec 8.14.2: u' = u * W - 1/2, i0 = floor(u'), alpha = frac(u').
    const float x = uv.x * float(map.width()) - 0.5f;
    const float y = uv.y * float(map.height()) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float ax = x - fx, ay = y - fy;
    // Indices beyond int64 cannot come from a finite float uv of a sane map; clamp for safety.
    const auto toIndex = [](float f) { return int64_t(std::clamp(f, -4.0e18f, 4.0e18f)); };
    const int64_t i = toIndex(fx), j = toIndex(fy);
    const float h00 = map.texel(i, j, wrap), h10 = map.texel(i + 1, j, wrap);
    const float h01 = map.texel(i, j + 1, wrap), h11 = map.texel(i + 1, j + 1, wrap);
    return glm::mix(glm::mix(h00, h10, ax), glm::mix(h01, h11, ax), ay);
}

int stepCap(const TechniqueSettings& settings) {
    const TechniqueSettings s = settings.sanitized();
    switch (s.kind) {
        case TechniqueKind::Flat: return 0;
        case TechniqueKind::Parallax:
        case TechniqueKind::OffsetLimited: return 1;
        case TechniqueKind::Steep: return s.maxSteps + 1;
        case TechniqueKind::Pom: return std::max(s.minSteps, s.maxSteps) + 1;
        case TechniqueKind::Relief:
        case TechniqueKind::Secant: return s.maxSteps + 1 + s.refineSteps;
    }
    return 0;
}

TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, bool recordSamples) {
    const TechniqueSettings s = settings.sanitized();
    TechniqueResult result;
    Twin twin{&map, wrap, recordSamples ? &result.samples : nullptr};
    const Twin::TechniqueParams p{s.heightScale, s.referencePlane, s.minSteps, s.maxSteps, s.refineSteps};
    result.uv = twin.plabRunTechnique(int(s.kind), To, eyeTS, p, result.steps);
    return result;
}

}  // namespace plab
