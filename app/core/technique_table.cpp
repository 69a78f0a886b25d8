// The technique table (core/technique_table.h) and what is derived from it alone: names, step
// caps, the settings' clamps. The GLSL ids are checked against it in technique.cpp (static_assert)
// and tests/core/technique_test.cpp.
#include "core/technique_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace plab {
namespace {

using K = TechniqueKind;
using S = TechniqueSettings;

// [SECTION] settings, in preset order ------------------------------------------------------------
enum SettingIndex { kHeightScale, kReferencePlane, kMinSteps, kMaxSteps, kRefineSteps, kConeSteps, kDistanceSteps,
                    kDistanceLayers, kMaxmipSteps, kLayersPerPx, kMaxmipLodPx, kFilterReads, kSettingCount };

const std::array<SettingInfo, kSettingCount>& settingTable() {
    static const std::array<SettingInfo, kSettingCount> table = {{
        {kHeightScaleRange.key, "Height scale", "s, in uv units (0.05 = a twentieth of a tile)", kHeightScaleRange,
         SettingType::Float, SettingRole::Relief, true, true, "%.4f", &S::heightScale},
        {kReferencePlaneRange.key, "Reference plane",
         "r: the height lying on the polygon (1 carves the relief in, 0 raises it)", kReferencePlaneRange,
         SettingType::Float, SettingRole::Relief, true, false, "%.3f", &S::referencePlane},
        {kMinStepsRange.key, "Min steps", "fewest linear-search steps (pom: the layers seen head-on)", kMinStepsRange,
         SettingType::Int, SettingRole::Steps, true, true, nullptr, nullptr, &S::minSteps},
        {kMaxStepsRange.key, "Max steps", "most linear-search steps (pom: the layers at grazing angles)",
         kMaxStepsRange, SettingType::Int, SettingRole::Steps, true, true, nullptr, nullptr, &S::maxSteps},
        {kRefineStepsRange.key, "Refine steps",
         "binary / secant refinement steps (cone: binary steps after the cone steps; distance: exact patch "
         "tests near the relief, fetches beyond distance_steps; 0 = sphere tracing only)",
         kRefineStepsRange, SettingType::Int, SettingRole::Steps, true, false, nullptr, nullptr, &S::refineSteps},
        {kConeStepsRange.key, "Cone steps", "cone: relaxed cone steps", kConeStepsRange, SettingType::Int,
         SettingRole::Steps, false, true, nullptr, nullptr, &S::coneSteps},
        {kDistanceStepsRange.key, "Distance steps",
         "distance: fetches of the trace (sphere steps, and exact patch tests near the relief)", kDistanceStepsRange,
         SettingType::Int, SettingRole::Steps, false, true, nullptr, nullptr, &S::distanceSteps},
        {kDistanceLayersRange.key, "Distance layers",
         "distance: height layers of the distance volume (its u, v resolution is the map's), built at load for the "
         "preset's height_scale",
         kDistanceLayersRange, SettingType::Int, SettingRole::Structure, false, false, nullptr, nullptr,
         &S::distanceLayers},
        {kMaxmipStepsRange.key, "Maxmip steps",
         "maxmip: most pyramid nodes + patch tests per pixel (its cap); below it the answer is the exact hit",
         kMaxmipStepsRange, SettingType::Int, SettingRole::Steps, false, true, nullptr, nullptr, &S::maxmipSteps},
        {kLayersPerPxRange.key, "Layers per px",
         "steep, pom, relief, secant: layers from the pixel's footprint, this many per screen pixel the ray "
         "crosses in the slab (the angle's count, max_steps, stays the most); 0 = off",
         kLayersPerPxRange, SettingType::Int, SettingRole::Steps, false, false, nullptr, nullptr, &S::layersPerPx, true},
        {kMaxmipLodPxRange.key, "Maxmip LOD px",
         "maxmip: stop the descent at a pyramid node at most this many screen pixels wide and answer where the ray "
         "meets its top (short of B, within the node); 0 = exact",
         kMaxmipLodPxRange, SettingType::Int, SettingRole::Steps, false, false, nullptr, nullptr, &S::maxmipLodPx, true},
        {kFilterReadsRange.key, "Filtered reads",
         "steep, pom, relief, secant: 1 = height reads filtered to the pixel's footprint (the map's box-filtered mip "
         "chain at the footprint's LOD, so distant relief does not alias); errors stay measured against level 0",
         kFilterReadsRange, SettingType::Int, SettingRole::Steps, false, false, nullptr, nullptr, &S::filterReads, true},
    }};
    return table;
}

const SettingInfo* setting(SettingIndex i) { return &settingTable()[size_t(i)]; }

// [SECTION] techniques, by id --------------------------------------------------------------------
// POM's layer count runs from min_steps head-on to max_steps at grazing views; the bench sweeps
// max_steps and keeps a quarter of it (at least 4) head-on.
int pomBenchMinSteps(const S& s) { return std::max(4, s.maxSteps / 4); }

const std::array<TechniqueInfo, kTechniqueCount>& techniqueTable() {
    static const std::array<TechniqueInfo, kTechniqueCount> table = [] {
        const SettingUse s{setting(kHeightScale), {}, {}};
        const SettingUse r{setting(kReferencePlane), {}, {}};
        const SettingUse refine6{setting(kRefineSteps), {6}, {6}};
        // The footprint limits: off first, so a sweep's first points are the angle-only ones.
        const SettingUse layersPerPx{setting(kLayersPerPx), {0, 4}, {0}};
        const SettingUse pomLayersPerPx{setting(kLayersPerPx), {0, 2, 4, 8}, {0, 4}};
        const SettingUse filterReads{setting(kFilterReads), {0}, {0}};
        const SettingUse pomFilterReads{setting(kFilterReads), {0, 1}, {0}};
        return std::array<TechniqueInfo, kTechniqueCount>{{
            {K::Flat, "flat", "no offset (uv = To)", {}, [](const S&) { return 0; }, kNoStructure},
            {K::Parallax, "parallax", "one fetch: Tn = To + s (h(To) - r) E.xy / E.z (Kaneko et al. 2001)", {s, r},
             [](const S&) { return 1; }, kNoStructure},
            {K::OffsetLimited, "offset_limited", "parallax without the 1 / E.z (Welsh 2004)", {s, r},
             [](const S&) { return 1; }, kNoStructure},
            {K::Steep, "steep", "linear layers, the first sample below (McGuire & McGuire 2005)",
             {s, r, {setting(kMaxSteps), {4, 8, 16, 32, 64, 128, 256}, {8, 32}}, layersPerPx, filterReads},
             [](const S& t) { return t.maxSteps + 1; }, kNoStructure},
            {K::Pom, "pom",
             "view-dependent layer count, the last segment intersected linearly (Tatarchuk 2006)",
             {s, r, {setting(kMaxSteps), {8, 16, 32, 64, 128, 256}, {8, 32}}, {setting(kMinSteps), {}, {}, pomBenchMinSteps},
              pomLayersPerPx, pomFilterReads},
             [](const S& t) { return std::max(t.minSteps, t.maxSteps) + 1; }, kNoStructure},
            {K::Relief, "relief", "linear search, then binary search (Policarpo, Oliveira & Comba 2005)",
             {s, r, {setting(kMaxSteps), {4, 8, 16, 32, 64}, {8}}, {setting(kRefineSteps), {3, 6}, {4}}, layersPerPx, filterReads},
             [](const S& t) { return t.maxSteps + 1 + t.refineSteps; }, kNoStructure},
            {K::Secant, "secant", "linear search, then bracketing secant steps (Risser, Shah & Pattanaik 2007)",
             {s, r, {setting(kMaxSteps), {4, 8, 16, 32, 64}, {8}}, {setting(kRefineSteps), {2, 4}, {2}}, layersPerPx, filterReads},
             [](const S& t) { return t.maxSteps + 1 + t.refineSteps; }, kNoStructure},
            {K::Cone, "cone", "relaxed cone stepping over a cone map, then binary search (Policarpo & Oliveira 2007)",
             {s, r, {setting(kConeSteps), {8, 16, 32, 64, 128}, {16}}, refine6},
             [](const S& t) { return t.coneSteps + t.refineSteps; }, kNeedsConeMap},
            {K::Distance, "distance",
             "sphere tracing a distance volume, exact patch tests near the relief (Donnelly 2005)",
             {s, r, {setting(kDistanceSteps), {8, 16, 32, 64, 128}, {16}}, refine6, {setting(kDistanceLayers), {}, {}}},
             [](const S& t) { return t.distanceSteps + t.refineSteps; }, kNeedsDistanceVolume, true},
            {K::Maxmip, "maxmip",
             "max-pyramid traversal with the exact patch test: B up to float rounding (Tevs, Ihrke & Seidel 2008)",
             {s, r, {setting(kMaxmipSteps), {64, 256, 1024}, {1024}}, {setting(kMaxmipLodPx), {0, 1, 2}, {0, 1}}},
             [](const S& t) { return t.maxmipSteps; },
             kNeedsMaxPyramid, true},
        }};
    }();
    return table;
}

}  // namespace

// [SECTION] settings -----------------------------------------------------------------------------
double SettingInfo::get(const TechniqueSettings& s) const {
    switch (type) {
        case SettingType::Float: return double(s.*floatField);
        case SettingType::Int: return double(s.*intField);
    }
    return 0.0;
}

void SettingInfo::set(TechniqueSettings& s, double value) const {
    switch (type) {
        case SettingType::Float: s.*floatField = float(value); return;
        case SettingType::Int: s.*intField = int(std::lround(value)); return;
    }
}

bool SettingInfo::isDefault(const TechniqueSettings& s) const { return get(s) == defaultValue(); }

std::string SettingInfo::option() const {
    std::string o = std::string("--") + key;
    std::replace(o.begin(), o.end(), '_', '-');
    return o;
}

const SettingUse* TechniqueInfo::use(const SettingInfo& s) const {
    for (const SettingUse& u : settings)
        if (u.setting == &s) return &u;
    return nullptr;
}

std::span<const SettingInfo> techniqueSettings() { return settingTable(); }

const SettingInfo* findSetting(std::string_view key) {
    for (const SettingInfo& s : settingTable())
        if (key == s.key) return &s;
    return nullptr;
}

std::span<const TechniqueInfo> techniques() { return techniqueTable(); }

const TechniqueInfo* findTechnique(TechniqueKind kind) {
    const int k = int(kind);
    return k >= 0 && k < kTechniqueCount ? &techniqueTable()[size_t(k)] : nullptr;
}

SettingValues stepSettings(const TechniqueSettings& s) {
    SettingValues values;
    if (const TechniqueInfo* info = findTechnique(s.kind))
        for (const SettingUse& u : info->settings)
            if (u.setting->role == SettingRole::Steps) values.emplace_back(u.setting, int(u.setting->get(s)));
    return values;
}

std::string settingsKey(const SettingValues& values) {
    std::string key;
    for (const auto& [info, value] : values) {
        if (info->offAtZero && value == 0) continue;
        if (!key.empty()) key += ',';
        key.append(info->key).append("=").append(std::to_string(value));
    }
    return key;
}

// [SECTION] what technique.h declares, from the table --------------------------------------------
const char* techniqueName(TechniqueKind kind) {
    const TechniqueInfo* info = findTechnique(kind);
    return info ? info->name : "unknown";
}

std::optional<TechniqueKind> techniqueFromName(std::string_view name) {
    for (const TechniqueInfo& t : techniqueTable())
        if (name == t.name) return t.kind;
    return std::nullopt;
}

std::string_view techniqueNameList() {
    static const std::string list = [] {
        std::string s;
        for (const TechniqueInfo& t : techniqueTable()) s += (s.empty() ? "" : ", ") + std::string(t.name);
        return s;
    }();
    return list;
}

TechniqueSettings TechniqueSettings::sanitized() const {
    TechniqueSettings s = *this;
    for (const SettingInfo& info : settingTable()) info.set(s, info.range.clamp(info.get(*this), info.defaultValue()));
    return s;
}

int stepCap(const TechniqueSettings& settings) {
    const TechniqueInfo* info = findTechnique(settings.kind);
    return info ? info->stepCap(settings.sanitized()) : 0;
}

bool readsFilteredHeights(const TechniqueSettings& s) {
    const TechniqueInfo* info = findTechnique(s.kind);
    return s.filterReads != 0 && info && info->reads(*setting(kFilterReads));
}

bool needsResources(TechniqueKind kind) {
    const TechniqueInfo* info = findTechnique(kind);
    return info && info->structures != kNoStructure;
}

}  // namespace plab
