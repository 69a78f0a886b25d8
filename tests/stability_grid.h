// The stability grid's definition, shared by the CPU run (tests/core/stability_test.cpp) and the
// GPU run (tests/gl/stability_gpu_test.cpp): the factors, the all-pairs covering design, the
// inputs of each case, and the per-technique table of what must hold, with the check itself.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/generators.h"
#include "core/limits.h"
#include "core/technique.h"

namespace plab::grid {

// [SECTION] what must hold, per technique ---------------------------------------------------------
enum class Bound {
    Identity,        // flat: uv == To
    ParallaxOffset,  // |uv - To| <= s |E.xy| / max(E.z, PLAB_PARALLAX_MIN_EZ)
    LimitedOffset,   // |uv - To| <= s |E.xy|
    OnRayInSlab,     // uv = To + z E.xy/E.z with z in [-s r, s (1 - r)]
};

struct TechniqueBound {
    TechniqueKind kind;
    Bound bound;
    bool errorShrinksWithSteps;  // mean error over random rays never grows with steps and falls below a quarter
    bool exactWhereCapNotReached;
};

inline const TechniqueBound kBounds[] = {
    {TechniqueKind::Flat, Bound::Identity, false, false},
    {TechniqueKind::Parallax, Bound::ParallaxOffset, false, false},
    {TechniqueKind::OffsetLimited, Bound::LimitedOffset, false, false},
    {TechniqueKind::Steep, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Pom, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Relief, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Secant, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Cone, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Distance, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Maxmip, Bound::OnRayInSlab, false, true},
};
static_assert(std::size(kBounds) == size_t(kTechniqueCount), "every technique needs its row");

inline constexpr float kParallaxMinEz = 1e-3f;  // PLAB_PARALLAX_MIN_EZ (shaders/techniques/common.glsl)
inline constexpr float kMinEz = 1e-7f;          // PLAB_MIN_EZ
inline constexpr double kMaxExactPatches = 4194304.0;  // PLAB_MAXMIP_MAX_PATCHES (techniques/patch.glsl)

// [SECTION] the factors and an all-pairs covering design -----------------------------------------
struct Factor {
    const char* name;
    int levels;
};
inline const Factor kFactors[] = {
    {"elevation", 11}, {"eye_form", 7}, {"azimuth", 4}, {"height_scale", 7}, {"reference_plane", 3},
    {"steps", 4},      {"map", 7},      {"wrap", 2},    {"uv_offset", 3},    {"position", 3},
};
inline constexpr int kFactorCount = int(std::size(kFactors));

inline const double kElevationsRad[] = {1.5707963267948966, 0.7853981633974483, 0.17453292519943295, 0.017453292519943295,
                                 1e-2, 1e-4, 1e-6, 0.0, -1e-3, -0.5235987755982988, -1.5707963267948966};
inline const double kAzimuthsRad[] = {0.0, 0.6457718232379019, 1.5707963267948966, 3.490658503988659};
inline const float kHeightScales[] = {0.0f, 1e-6f, 0.05f, 2.0f, 10.0f, -1.0f, NAN};
inline const float kReferencePlanes[] = {0.0f, 0.5f, 1.0f};
inline const int kSteps[] = {0, 1, 8, 1000000};
inline const float kUvOffsets[] = {0.0f, 1024.0f, 65536.0f};
inline const glm::vec2 kPositions[] = {{0.37f, 0.61f}, {0.0f, 0.0f}, {0.999f, 0.5f}};

using Row = std::array<int, kFactorCount>;

// Greedy all-pairs (AETG-style, deterministic): each new row starts from the first uncovered
// pair and picks, factor by factor, the level covering the most uncovered pairs.
inline std::vector<Row> allPairs() {
    std::map<std::array<int, 4>, bool> uncovered;
    for (int a = 0; a < kFactorCount; ++a)
        for (int b = a + 1; b < kFactorCount; ++b)
            for (int i = 0; i < kFactors[a].levels; ++i)
                for (int j = 0; j < kFactors[b].levels; ++j) uncovered[{a, i, b, j}] = true;
    std::vector<Row> rows;
    while (!uncovered.empty()) {
        const auto seed = uncovered.begin()->first;
        Row row;
        row.fill(-1);
        row[size_t(seed[0])] = seed[1];
        row[size_t(seed[2])] = seed[3];
        for (int f = 0; f < kFactorCount; ++f) {
            if (row[size_t(f)] >= 0) continue;
            int best = 0, bestGain = -1;
            for (int level = 0; level < kFactors[f].levels; ++level) {
                int gain = 0;
                for (int g = 0; g < kFactorCount; ++g) {
                    if (g == f || row[size_t(g)] < 0) continue;
                    const auto key = f < g ? std::array<int, 4>{f, level, g, row[size_t(g)]}
                                           : std::array<int, 4>{g, row[size_t(g)], f, level};
                    gain += int(uncovered.count(key));
                }
                if (gain > bestGain) best = level, bestGain = gain;
            }
            row[size_t(f)] = best;
        }
        for (int a = 0; a < kFactorCount; ++a)
            for (int b = a + 1; b < kFactorCount; ++b) uncovered.erase({a, row[size_t(a)], b, row[size_t(b)]});
        rows.push_back(row);
    }
    return rows;
}

// [SECTION] inputs --------------------------------------------------------------------------------
inline const HeightMap& mapFor(int level) {
    static std::map<int, HeightMap> maps;
    if (auto it = maps.find(level); it != maps.end()) return it->second;
    GeneratorSpec spec;
    spec.width = spec.height = 32;
    switch (level) {
        case 0: spec.name = "constant", spec.params = {{"value", 0.0}}; break;
        case 1: spec.name = "constant", spec.params = {{"value", 1.0}}; break;
        case 2: spec.name = "spikes", spec.params = {{"density", 0.05}}; break;
        case 3: spec.name = "pillars", spec.params = {{"count", 8}, {"width", 0.1}}; break;
        case 4: spec.name = "steps", spec.params = {{"count", 4}}; break;
        case 5: spec.name = "noise"; break;
        default: spec.name = "constant", spec.params = {{"value", 0.7}}, spec.width = spec.height = 1; break;
    }
    return maps.emplace(level, generateHeightMap(spec)).first->second;
}
inline const char* kMapNames[] = {"const0", "const1", "spikes", "pillars", "steps", "noise", "1x1"};

inline glm::vec3 eyeFor(const Row& row) {
    const double el = kElevationsRad[row[0]], az = kAzimuthsRad[row[2]];
    glm::vec3 e(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)), float(std::sin(el)));
    switch (row[1]) {
        case 1: return e * 1000.0f;  // unnormalised, long
        case 2: return e * 1e-3f;    // unnormalised, short
        case 3: return glm::vec3(0.0f);
        case 4: return glm::vec3(NAN, e.y, e.z);
        case 5: return glm::vec3(e.x, e.y, INFINITY);
        case 6: return glm::vec3(e.x, -INFINITY, e.z);
        default: return e;
    }
}

struct Case {
    Row row;
    TechniqueSettings settings;
    glm::vec3 eye;
    glm::vec2 To;
    const HeightMap* map;
    Wrap wrap;
};

inline Case makeCase(const Row& row, TechniqueKind kind) {
    Case c;
    c.row = row;
    c.settings.kind = kind;
    c.settings.heightScale = kHeightScales[row[3]];
    c.settings.referencePlane = kReferencePlanes[row[4]];
    c.settings.minSteps = c.settings.maxSteps = c.settings.refineSteps = kSteps[row[5]];
    c.settings.coneSteps = c.settings.distanceSteps = c.settings.maxmipSteps = kSteps[row[5]];
    c.map = &mapFor(row[6]);
    c.wrap = row[7] ? Wrap::Clamp : Wrap::Repeat;
    c.To = kPositions[row[9]] + glm::vec2(kUvOffsets[row[8]]);
    c.eye = eyeFor(row);
    return c;
}

inline std::string describe(const Case& c) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s el=%.3g rad eye_form=%d s=%g r=%g steps=%d map=%s %s To=(%.9g, %.9g)",
                  techniqueName(c.settings.kind), kElevationsRad[c.row[0]], c.row[1], c.settings.heightScale,
                  c.settings.referencePlane, kSteps[c.row[5]], kMapNames[c.row[6]], wrapName(c.wrap), c.To.x, c.To.y);
    return buf;
}

// The eye as the techniques see it: normalised when finite and non-zero.
inline glm::vec3 unitEye(glm::vec3 e) {
    const float len = glm::length(e);
    return std::isfinite(len) && len > 0.0f ? e / len : glm::vec3(0.0f);
}

// Rounding allowance for uv = To + offset in float: a few ulps of |uv| (the offset itself is
// exact to ~1e-6 relative).
inline double roundingAllowance(glm::vec2 To, double bound) {
    const double mag = std::max(std::abs(To.x), std::abs(To.y)) + bound;
    return 4.0 * double(std::nextafter(float(mag), INFINITY) - float(mag)) + 1e-5 * bound;
}


// The check of one result against kBounds: nullopt when it holds, else what failed
// ("non-finite", "step cap", "unusable eye", "bound", "off ray").
inline std::optional<std::string> checkResult(const Case& c, const TechniqueBound& tb, glm::vec2 uv, int steps,
                                              std::string* detail = nullptr) {
    const TechniqueSettings s = c.settings.sanitized();
    const glm::vec3 E = unitEye(c.eye);
    const bool usable = E.z >= kMinEz;
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return "non-finite";
    if (steps < 0 || steps > stepCap(c.settings)) return "step cap";
    if (!usable && tb.bound != Bound::Identity && !(uv == c.To && steps == 0)) return "unusable eye";
    // No fetch at all is the documented answer only for an unusable eye, s = 0 (and flat), and for
    // cone and maxmip on a ray that crosses more than 2^22 patches (PLAB_MAXMIP_MAX_PATCHES, cone's
    // cell-index limit: float patch indices are no longer exact; maxmip reports its cap reached):
    // a technique that returns without looking at the map is broken, not stable.
    const double spanPatches = usable ? double(s.heightScale) * std::hypot(double(E.x), double(E.y)) / E.z *
                                            std::max(c.map->width(), c.map->height())
                                      : 0.0;
    const bool beyondIndexRange = (tb.kind == TechniqueKind::Cone || tb.kind == TechniqueKind::Maxmip) &&
                                  spanPatches >= kMaxExactPatches / 2.0;
    if (usable && s.heightScale > 0.0f && tb.bound != Bound::Identity && steps == 0 && !beyondIndexRange)
        return "no fetch";
    const glm::dvec2 off = glm::dvec2(uv) - glm::dvec2(c.To);
    const double offLen = glm::length(off);
    const double exy = std::hypot(double(E.x), double(E.y));
    double bound = 0.0;
    switch (tb.bound) {
        case Bound::Identity: bound = 0.0; break;
        case Bound::ParallaxOffset: bound = s.heightScale * exy / std::max(double(E.z), double(kParallaxMinEz)); break;
        case Bound::LimitedOffset: bound = s.heightScale * exy; break;
        case Bound::OnRayInSlab:
            bound = usable ? s.heightScale * std::max(s.referencePlane, 1.0f - s.referencePlane) * exy / E.z : 0.0;
            break;
    }
    const double allowance = tb.bound == Bound::Identity ? 0.0 : roundingAllowance(c.To, bound);
    if (!(offLen <= bound + allowance)) {
        if (detail) *detail = "offset " + std::to_string(offLen) + " > bound " + std::to_string(bound);
        return "bound";
    }
    if (tb.bound == Bound::OnRayInSlab && usable && offLen > allowance) {
        // On the ray: the offset is parallel to E.xy, and its height z = offset . dir / |dir|^2 lies
        // in the slab (never above the entry, never below the exit: no marching backwards).
        const glm::dvec2 dir = glm::dvec2(E.x, E.y) / double(E.z);
        const double z = glm::dot(off, dir) / glm::dot(dir, dir);
        const double across = std::abs(off.x * dir.y - off.y * dir.x) / glm::length(dir);
        const double zTol = allowance / glm::length(dir);
        if (across > allowance || z > s.heightScale * (1.0 - s.referencePlane) + zTol ||
            z < -s.heightScale * s.referencePlane - zTol) {
            if (detail) *detail = "z " + std::to_string(z) + ", across " + std::to_string(across);
            return "off ray";
        }
    }
    return std::nullopt;
}

}  // namespace plab::grid
