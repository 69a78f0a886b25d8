// CPU twins of the techniques: shaders/techniques/*.glsl compiled as C++ over GLM inside a struct
// that supplies heightAt() and sample recording; the one function that fills their parameter
// block; the structures each needs. The GLSL's #defines live in this translation unit only (no
// header includes the shared source but technique_params.h, whose params.glsl defines nothing).
// Names, ranges, caps and clamps come from the table (core/technique_table.cpp).
#include "core/technique.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <glm/glm.hpp>

#include "core/limits.h"
#include "core/technique_table.h"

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
    const TechniqueResources* resources = nullptr;

    // The portable cost, as glsl_prelude.glsl declares it for the GPU: every fetch below adds one,
    // every technique loop pass one; plabRunTechnique resets both.
    mutable int plabFetchCount = 0;
    mutable int plabIterationCount = 0;

    // filter_reads: GL's LINEAR_MIPMAP_LINEAR at lod plabHeightLod > 0 (GL 4.5 spec 8.14.3: levels
    // floor(lod) and the next, up to the last, mixed by the fraction), over the chain of
    // heightMipChain; level 0 (plabHeightLod 0) is the plain bilinear fetch.
    mutable float plabHeightLod = 0.0f;
    float heightAt(vec2 uv) const {
        ++plabFetchCount;
        if (!(plabHeightLod > 0.0f) || !resources || !resources->heightMips) return sampleBilinearF(*map, wrap, uv);
        const std::vector<HeightMap>& chain = *resources->heightMips;
        const int last = int(chain.size());
        auto level = [&](int k) { return sampleBilinearF(k == 0 ? *map : chain[size_t(k - 1)], wrap, uv); };
        const float d = std::floor(plabHeightLod);
        if (d >= float(last)) return level(last);
        const int d1 = int(d);
        return glm::mix(level(d1), level(d1 + 1), plabHeightLod - d);
    }
    // The fetches of the structure-based techniques (GLSL: texelFetch / textureLod, parallax.frag).
    // Indices arrive in range from the shared code; they are clamped anyway so that no caller can
    // read outside the arrays.
    vec4 patchCornersAt(ivec2 cell, bool repeat) const {  // GLSL: one textureGather, the same order
        ++plabFetchCount;
        const Wrap w = repeat ? Wrap::Repeat : Wrap::Clamp;
        int64_t i0, i1, j0, j1;
        cellCorners(cell.x, map->width(), w, i0, i1);
        cellCorners(cell.y, map->height(), w, j0, j1);
        return vec4(map->texel(i0, j1, Wrap::Clamp), map->texel(i1, j1, Wrap::Clamp), map->texel(i1, j0, Wrap::Clamp),
                    map->texel(i0, j0, Wrap::Clamp));
    }
    // GLSL: texelFetch of the flat buffer at `index`; the level is the one the shader means to
    // read, so an index outside that level's texels (a layout slip) reads its nearest texel and
    // shows as a disagreement with the GPU rather than as another level's value.
    vec2 maxMinAt(int level, int index) const {
        ++plabFetchCount;
        if (!resources || !resources->pyramid) return vec2(1.0f, 0.0f);
        const MaxPyramid& p = *resources->pyramid;
        const MaxPyramid::Level& l = p.level(std::clamp(level, 0, p.levelCount() - 1));
        const int64_t local = std::clamp<int64_t>(int64_t(index) - l.first, 0, int64_t(l.maxHeight.size()) - 1);
        return vec2(l.maxHeight[size_t(local)], l.minHeight[size_t(local)]);
    }
    float coneAt(ivec2 cell) const {
        ++plabFetchCount;
        if (!resources || !resources->coneMap) return 0.0f;
        const ConeMap& c = *resources->coneMap;
        return c.at(std::clamp(cell.x, 0, c.width() - 1), std::clamp(cell.y, 0, c.height() - 1));
    }
    float distanceAt(vec3 uvw) const {
        ++plabFetchCount;
        if (!resources || !resources->distanceVolume) return 0.0f;
        return sampleDistanceF(*resources->distanceVolume, uvw);
    }
    void record(vec2 uv, float z) const {
        if (samples) samples->push_back(vec3(uv.x, uv.y, z));
    }

    // The includer supplies the parameter struct (GLSL: common/params_block.glsl); here it is the
    // header's, compiled from the same techniques/params.glsl.
    using TechniqueParams = plab::TechniqueParams;
#include "techniques/dispatch.glsl"
};

#undef PLAB_OUT
#undef PLAB_INOUT
#undef PLAB_RECORD

// The table's ids (its kinds) are the GLSL's.
static_assert(PLAB_TECH_MAXMIP + 1 == kTechniqueCount, "technique ids out of step with common.glsl");
static_assert(PLAB_TECH_FLAT == int(TechniqueKind::Flat) && PLAB_TECH_PARALLAX == int(TechniqueKind::Parallax) &&
                  PLAB_TECH_OFFSET_LIMITED == int(TechniqueKind::OffsetLimited) &&
                  PLAB_TECH_STEEP == int(TechniqueKind::Steep) && PLAB_TECH_POM == int(TechniqueKind::Pom) &&
                  PLAB_TECH_RELIEF == int(TechniqueKind::Relief) && PLAB_TECH_SECANT == int(TechniqueKind::Secant) &&
                  PLAB_TECH_CONE == int(TechniqueKind::Cone) && PLAB_TECH_DISTANCE == int(TechniqueKind::Distance) &&
                  PLAB_TECH_MAXMIP == int(TechniqueKind::Maxmip),
              "technique ids out of step with common.glsl");
static_assert(PLAB_MAX_STEPS_CAP == kMaxStepsCap && PLAB_MAX_REFINE_CAP == kMaxRefineCap &&
                  PLAB_MAXMIP_CAP == kMaxmipCap,
              "caps out of step with common.glsl");

}  // namespace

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

TechniqueResources techniqueResources(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap,
                                      const WorkControl& control) {
    const TechniqueSettings s = settings.sanitized();
    TechniqueResources r;
    if (map.empty()) return r;
    const TechniqueInfo* info = findTechnique(s.kind);
    const unsigned needs = info ? info->structures : kNoStructure;
    const bool larger = (needs & (kNeedsConeMap | kNeedsDistanceVolume)) != 0;  // then the pyramid's share is ms
    if (readsFilteredHeights(s)) r.heightMips = cachedHeightMips(map);
    if (needs & kNeedsMaxPyramid) r.pyramid = cachedMaxPyramid(map, wrap, larger ? control.cancelOnly() : control);
    if (needs & kNeedsConeMap) r.coneMap = cachedConeMap(map, wrap, control);
    if ((needs & kNeedsDistanceVolume) && s.heightScale > 0.0f)
        r.distanceVolume = cachedDistanceVolume(map, wrap, s.distanceLayers, s.heightScale, control);
    return r;
}

TechniqueParams techniqueParams(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap,
                                const TechniqueResources& resources) {
    const TechniqueSettings s = settings.sanitized();
    const DistanceVolume* volume = resources.distanceVolume.get();
    TechniqueParams p{};
    p.heightScale = s.heightScale;
    p.referencePlane = s.referencePlane;
    p.minSteps = s.minSteps;
    p.maxSteps = s.maxSteps;
    p.refineSteps = s.refineSteps;
    p.coneSteps = s.coneSteps;
    p.distanceSteps = s.distanceSteps;
    p.maxmipSteps = s.maxmipSteps;
    // Only for the techniques that read them (the table), so a stray key cannot change another. The
    // twin fills this per call, per pixel in its loops: the settings are looked up once.
    static const SettingInfo& layersPerPx = *findSetting(kLayersPerPxRange.key);
    static const SettingInfo& maxmipLodPx = *findSetting(kMaxmipLodPxRange.key);
    const TechniqueInfo* info = findTechnique(s.kind);
    p.layersPerPx = info && info->reads(layersPerPx) ? s.layersPerPx : 0;
    p.maxmipLodPx = info && info->reads(maxmipLodPx) ? s.maxmipLodPx : 0;
    // No chain to read (not filtered, or not in `resources`): the level-0 fetch.
    p.filterReads = readsFilteredHeights(s) && resources.heightMips ? 1 : 0;
    p.heightLevels = p.filterReads ? 1 + int(resources.heightMips->size()) : 1;
    p.stepCap = stepCap(s);
    p.mapWidth = map.width();
    p.mapHeight = map.height();
    p.wrapRepeat = wrap == Wrap::Repeat ? 1 : 0;
    p.pyramidLevels = resources.pyramid ? resources.pyramid->levelCount() : 0;
    p.distanceVoxel = volume ? volume->voxel() : glm::vec3(0.0f);
    p.distanceScale = volume ? volume->heightScale() : 0.0f;
    if (resources.pyramid) {
        const MaxPyramid::Level& root = resources.pyramid->level(resources.pyramid->levelCount() - 1);
        p.pyramidMax = root.at(0, 0);
    } else {
        p.pyramidMax = 1.0f;
    }
    return p;
}

float sampleDistanceF(const DistanceVolume& volume, glm::vec3 uvw) {
    // GL 4.5 core spec 8.14.2 in three dimensions; w always clamps to the edge.
    const glm::ivec3 n = volume.size();
    const Wrap wrap = volume.wrap();
    float t[3], a[3];
    int64_t i[3];
    for (int k = 0; k < 3; ++k) {
        t[k] = uvw[k] * float(n[k]) - 0.5f;
        const float f = std::floor(t[k]);
        a[k] = t[k] - f;
        i[k] = int64_t(std::clamp(f, -4.0e18f, 4.0e18f));
    }
    auto index = [](int64_t v, int size, bool repeat) {
        if (repeat) {
            const int64_t m = v % size;
            return int(m < 0 ? m + size : m);
        }
        return int(std::clamp<int64_t>(v, 0, size - 1));
    };
    const bool repeat = wrap == Wrap::Repeat;
    float c[2][2][2];
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx)
                c[dz][dy][dx] = volume.at(index(i[0] + dx, n.x, repeat), index(i[1] + dy, n.y, repeat),
                                          index(i[2] + dz, n.z, false));
    auto lerp2 = [&](int dz) {
        return glm::mix(glm::mix(c[dz][0][0], c[dz][0][1], a[0]), glm::mix(c[dz][1][0], c[dz][1][1], a[0]), a[1]);
    };
    return glm::mix(lerp2(0), lerp2(1), a[2]);
}

TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, const TechniqueResources& resources, bool recordSamples) {
    return runTechnique(settings, map, wrap, To, eyeTS, resources, glm::vec4(0.0f), recordSamples);
}

TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, const TechniqueResources& resources, glm::vec4 footprint,
                             bool recordSamples) {
    const TechniqueSettings s = settings.sanitized();
    TechniqueResult result;
    Twin twin{&map, wrap, recordSamples ? &result.samples : nullptr, &resources};
    const TechniqueParams p = techniqueParams(s, map, wrap, resources);
    result.uv = twin.plabRunTechnique(int(s.kind), To, eyeTS, footprint, p, result.steps, result.capReached);
    result.fetches = twin.plabFetchCount;
    result.iterations = twin.plabIterationCount;
    return result;
}

TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, bool recordSamples) {
    const TechniqueResources resources =
        needsResources(settings.kind) ? techniqueResources(settings, map, wrap) : TechniqueResources{};
    return runTechnique(settings, map, wrap, To, eyeTS, resources, recordSamples);
}

}  // namespace plab
