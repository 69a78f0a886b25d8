// The parallax techniques by name, their settings, and their CPU twins. The twins run the very
// GLSL source in shaders/techniques/ (compiled as C++ over GLM, see technique.cpp), so the
// algorithm exists once; tests/gl check GPU and CPU agree pixel for pixel. What each technique
// reads, its ranges, labels and caps are one table: core/technique_table.h.
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/cone_map.h"
#include "core/distance_volume.h"
#include "core/heightmap.h"
#include "core/max_pyramid.h"
#include "core/technique_params.h"

namespace plab {

// Values match PLAB_TECH_* in shaders/techniques/common.glsl (checked by a test).
enum class TechniqueKind : int {
    Flat = 0, Parallax, OffsetLimited, Steep, Pom, Relief, Secant, Cone, Distance, Maxmip
};
inline constexpr int kTechniqueCount = 10;

// From the table (core/technique_table.h).
const char* techniqueName(TechniqueKind kind);
std::optional<TechniqueKind> techniqueFromName(std::string_view name);
// "flat, parallax, ..." for messages and help.
std::string_view techniqueNameList();

// The defaults here are the documented ones (docs/presets.md); the table reads them from here.
struct TechniqueSettings {
    TechniqueKind kind = TechniqueKind::Pom;
    float heightScale = 0.05f;    // s, uv units; kHeightScaleRange
    float referencePlane = 1.0f;  // r; kReferencePlaneRange
    int minSteps = 8;
    int maxSteps = 32;
    int refineSteps = 6;
    int coneSteps = 32;                       // cone: relaxed cone steps
    int distanceSteps = 32;                   // distance: fetches of the trace (sphere and march steps)
    int distanceLayers = 16;                  // distance: height layers of the distance volume (xy: the map's)
    int maxmipSteps = 512;                    // maxmip: node visits + patch tests (kMaxmipCap)
    // Steps spent where a pixel can show them (docs/design.md), read through the pixel's footprint;
    // 0 = off, and off wherever the footprint is unknown (a twin run without one) or singular.
    int layersPerPx = 0;                      // steep/pom/relief/secant: layers per screen px of ray
    int maxmipLodPx = 0;                      // maxmip: stop at nodes of at most this many screen px
    int filterReads = 0;                      // steep/pom/relief/secant: 1 = height reads at the footprint's LOD

    // Every field clamped to its documented range (core/limits.h); NaN becomes the default.
    TechniqueSettings sanitized() const;
    bool operator==(const TechniqueSettings&) const = default;
};

struct TechniqueResult {
    glm::vec2 uv{0.0f};
    int steps = 0;                   // height fetches made (maxmip: nodes + patches visited)
    std::vector<glm::vec3> samples;  // ray position (u, v, z) at each fetch, when recorded
    bool capReached = false;         // maxmip: its cap ran out before the hit (uv: last point above)
    int fetches = 0;                 // every texture read: height texel, pyramid node, cone cell, voxel
    int iterations = 0;              // passes through the technique's loops
};

// The precomputed structures cone, distance and maxmip read (core/cone_map.h, distance_volume.h,
// max_pyramid.h), built for one map and wrap. Null where the technique does not need it.
struct TechniqueResources {
    std::shared_ptr<const std::vector<HeightMap>> heightMips;  // filter_reads: heightMipChain
    std::shared_ptr<const MaxPyramid> pyramid;
    std::shared_ptr<const ConeMap> coneMap;
    std::shared_ptr<const DistanceVolume> distanceVolume;
};

// Whether the technique reads one of the structures (the table's `structures`).
bool needsResources(TechniqueKind kind);
// What `settings` needs, from the in-memory caches (built on first use, keyed by the map's
// content hash, so a second call or reopening a preset does not rebuild). Distance volumes are
// built for settings.heightScale. `control` (core/work_control.h) reaches every builder: a set
// cancel flag ends the build early with WorkCancelled; progress is the largest structure's.
TechniqueResources techniqueResources(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap,
                                      const WorkControl& control = {});

// The parameter block every technique reads (shaders/techniques/params.glsl), for `settings.sanitized()`
// on this map and wrap with these structures (a null one leaves its fields 0): what the twin runs
// with and what the renderer uploads to the GPU, so the two cannot be filled differently.
TechniqueParams techniqueParams(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap,
                                const TechniqueResources& resources);

// The CPU twin: runs `settings.sanitized()` at fragment To with texture-space eye vector E
// (unit, toward the eye), bilinear height fetches mirroring GL's (float, LOD 0, wrap as given).
// For cone, distance and maxmip pass `resources` (from techniqueResources, for this map and wrap);
// the overload without them looks them up in the caches on every call, which hashes the map:
// correct, but slow in a per-pixel loop.
TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, bool recordSamples = false);
TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, const TechniqueResources& resources, bool recordSamples = false);
// With the pixel's footprint, what the footprint limits (layers_per_px, maxmip_lod_px) read: (dFdx(To),
// dFdy(To)) in uv per pixel, as the GPU's fragment stage passes it (RenderTargets::footprint).
// Without one (the overloads above: zero) the limits are off, as they are where it is singular.
TechniqueResult runTechnique(const TechniqueSettings& settings, const HeightMap& map, Wrap wrap, glm::vec2 To,
                             glm::vec3 eyeTS, const TechniqueResources& resources, glm::vec4 footprint,
                             bool recordSamples = false);
// The footprint input from a J (core/screen_error.h footprintAt: columns dTo/dx, dTo/dy).
inline glm::vec4 footprintOf(const glm::dmat2& J) {
    return glm::vec4(float(J[0].x), float(J[0].y), float(J[1].x), float(J[1].y));
}

// Trilinear fetch of the distance volume at (u, v, height level w) as GL does it (float, repeat or
// clamp in u, v as the volume's wrap, clamp in w): what the twin's distanceAt() uses.
float sampleDistanceF(const DistanceVolume& volume, glm::vec3 uvw);

// GL-style bilinear fetch in float (what the twin and the GPU use; HeightMap::sample is the
// double-precision reference).
float sampleBilinearF(const HeightMap& map, Wrap wrap, glm::vec2 uv);

// Upper bound on steps (height fetches) a technique may make with these settings (the table's
// `stepCap` of the sanitized settings; 0 for a kind outside the enum).
int stepCap(const TechniqueSettings& settings);

}  // namespace plab
