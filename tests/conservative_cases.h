// What "conservative" (core/technique_table.h) is tested on, shared by the CPU twin's test
// (tests/core/conservative_test.cpp) and the GPU's (tests/gl/conservative_gpu_test.cpp): the maps
// where a step can pass an occluder (pits, holes, thin walls, pillars, bricks with vertical edges;
// the GPU test adds a shipped texture-set preset), each conservative technique at its default and
// at larger settings, and the tolerance on the signed error.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/generators.h"
#include "core/technique.h"
#include "core/technique_table.h"

namespace plab::test {

// A conservative answer lies on the ray at or before B; what it may pass B by is the float
// rounding of its final exact patch test (measured on these maps: at most 8.6e-5 texel on the
// CPU twin's random rays, 7.0e-4 on the GPU and on the twin at the GPU's inputs, on the texture
// set at 20 degrees; the twin/GPU tolerance of tests/gl/twin_test.cpp is 1e-3). The march that
// distance made near the relief until issue 23 passed B by up to 164 texels on the pillars here,
// 29 on the pits.
inline constexpr double kConservativeTolTexels = 2e-3;

// A ray can graze the relief: touch it, dip in by less than float can resolve, and leave (at a
// patch's edge, where the bilinear surface has a kink). In double that touch is B; a float
// technique may see the ray pass just above and answer the hit behind it, texels past B, without
// having stepped over any relief of measurable depth. Such an answer is a graze, not a passed
// occluder: the ray between B and the answer lies nowhere deeper than kGrazeDepth (relative to
// s) below the relief. Measured: -4.4e-8 at s = 0.06 (7.4e-7 s) on ufoai's vent_round at 20 deg,
// where a float position off by an ulp of x moves the height by more than that.
inline constexpr double kGrazeDepth = 1e-5;

// Deepest point below the relief (> 0: inside) of the ray from To along E between heights zFrom
// and zTo (double, the reference sampler), every 1/32 texel of horizontal travel and at both ends.
inline double deepestBetween(const HeightMap& map, Wrap wrap, glm::dvec2 To, glm::dvec3 E, double s, double r,
                             double zFrom, double zTo) {
    const glm::dvec2 dir(E.x / E.z, E.y / E.z);
    const double texelsPerZ = std::hypot(dir.x * map.width(), dir.y * map.height());
    const int n = std::clamp(int(std::ceil(std::abs(zTo - zFrom) * texelsPerZ * 32.0)), 1, 1 << 20);
    double deepest = -1e300;
    for (int k = 0; k <= n; ++k) {
        const double z = zFrom + (zTo - zFrom) * double(k) / double(n);
        const glm::dvec2 uv = To + dir * z;
        deepest = std::max(deepest, s * (map.sample(uv.x, uv.y, wrap) - r) - z);
    }
    return deepest;
}

// The height of the ray at the point of it nearest uv (the ray's horizontal line through To).
inline double rayHeightAt(glm::dvec2 To, glm::dvec3 E, glm::dvec2 uv) {
    const glm::dvec2 dir(E.x / E.z, E.y / E.z);
    const double len2 = dir.x * dir.x + dir.y * dir.y;
    return len2 > 0.0 ? ((uv.x - To.x) * dir.x + (uv.y - To.y) * dir.y) / len2 : 0.0;
}

struct ConservativeMap {
    const char* name;
    GeneratorSpec spec;
};

inline GeneratorSpec conservativeSpec(const char* name, std::map<std::string, double> params,
                                      int size = 256) {
    GeneratorSpec g;
    g.name = name;
    g.width = size;
    g.height = size;
    g.params = std::move(params);
    return g;
}

inline std::vector<ConservativeMap> conservativeMaps() {
    return {
        {"pits", conservativeSpec("pits", {})},
        {"holes", conservativeSpec("holes", {{"count", 24}, {"width", 0.12}}, 192)},
        // 200 texels over 6 rooms: the walls (a texel thick) do not sit on texel edges, where a wall
        // thinner than two texels would fall between texel centres.
        {"thin_walls", conservativeSpec("thin_walls", {{"count", 6}, {"thickness", 0.03}}, 200)},
        {"pillars", conservativeSpec("pillars", {{"count", 16}, {"width", 0.1}}, 160)},
        {"bricks", conservativeSpec("bricks", {{"bevel", 0}, {"variation", 0.3}}, 160)},
    };
}

// Each conservative technique at its default settings and at larger ones, and with its footprint
// limit where it has one (maxmip_lod_px: the answer is a node's top, still short of B).
struct ConservativeSetting {
    std::string name;
    TechniqueSettings settings;
};
// The footprint the twin-only test gives its random rays: a pixel 2 texels wide each way, so a
// 2-pixel limit stops at level 2 (nodes of 4 x 4 texels).
inline glm::vec4 conservativeFootprint(int width, int height) {
    return glm::vec4(2.0f / float(width), 0.0f, 0.0f, 2.0f / float(height));
}

inline std::vector<ConservativeSetting> conservativeSettings(float heightScale, float referencePlane) {
    std::vector<ConservativeSetting> out;
    for (const TechniqueInfo& info : techniques()) {
        if (!info.conservative) continue;
        TechniqueSettings base;
        base.kind = info.kind;
        base.heightScale = heightScale;
        base.referencePlane = referencePlane;
        out.push_back({std::string(info.name) + "_default", base});
        TechniqueSettings more = base;
        more.distanceSteps = 128;
        more.refineSteps = 32;
        more.distanceLayers = 32;
        more.maxmipSteps = 1024;
        out.push_back({std::string(info.name) + "_larger", more});
        if (info.reads(*findSetting(kMaxmipLodPxRange.key))) {
            TechniqueSettings lod = base;
            lod.maxmipLodPx = 2;
            out.push_back({std::string(info.name) + "_lod_2px", lod});
        }
    }
    return out;
}

}  // namespace plab::test
