// The one table of the techniques and of the settings they read (docs/design.md "Techniques"):
// per technique its id, name, settings, step cap and structures; per setting its JSON key, range,
// default, UI label and the bench's sweep. The preset reader and writer, `plab probe`'s options,
// the bench's sweep and labels, the editor's sliders and `plab --help` are generated from it.
// Data only: no GL, no JSON, no UI (tests/core/technique_table_test.cpp checks it).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "core/technique.h"

namespace plab {

enum class SettingType {
    Float,
    Int,
};

// What a setting is for, which decides who offers it.
enum class SettingRole {
    Relief,     // the relief itself (s, r): the exact hit, lighting and heat maps read it too
    Steps,      // a step count, the technique's cost: swept by the bench, `plab probe --max-steps` etc.
    Structure,  // a parameter of a structure built at load: changing it rebuilds the structure
};

struct SettingInfo {
    const char* key;    // JSON key; "--" + key with '-' for '_' is its command-line option
    const char* label;  // UI
    const char* doc;    // one line: help text, schema description
    ParamRange range;   // core/limits.h
    SettingType type;
    SettingRole role;
    // The preset writer writes it for every technique; otherwise only for a technique that reads
    // it, or when it differs from the default (so nothing a user set is lost).
    bool alwaysWritten;
    bool logarithmic;     // UI slider scale
    const char* format;   // UI number format (Float)
    float TechniqueSettings::*floatField = nullptr;  // the member holding it, by type
    int TechniqueSettings::*intField = nullptr;
    // A limit that 0 switches off (the footprint limits): settingsKey names it only when on, so the
    // settings without it keep their names.
    bool offAtZero = false;

    bool integer() const { return type != SettingType::Float; }
    double get(const TechniqueSettings& s) const;
    void set(TechniqueSettings& s, double value) const;  // integers are rounded
    // TechniqueSettings{}'s value: the default lives in the struct, the table reads it from there.
    double defaultValue() const { return get(TechniqueSettings{}); }
    bool isDefault(const TechniqueSettings& s) const;
    std::string option() const;  // "--max-steps"
};

// How a technique uses one of its settings, in the bench.
struct SettingUse {
    const SettingInfo* setting;
    std::vector<int> sweep;       // `plab bench`: the values swept (the technique's settings in
    std::vector<int> quickSweep;  // product, the first outermost); `--quick`: the small sweep
    // Set from the swept values instead of swept (POM's min_steps: max(4, max_steps / 4)).
    int (*derive)(const TechniqueSettings& swept) = nullptr;
};

// The structures a technique reads (core/max_pyramid.h, cone_map.h, distance_volume.h).
enum StructureFlags : unsigned {
    kNoStructure = 0u,
    kNeedsMaxPyramid = 1u << 0,
    kNeedsConeMap = 1u << 1,
    kNeedsDistanceVolume = 1u << 2,
};

struct TechniqueInfo {
    TechniqueKind kind;   // its id: PLAB_TECH_* in shaders/techniques/common.glsl
    const char* name;     // preset "name", --technique
    const char* summary;  // one line, for help
    std::vector<SettingUse> settings;  // what it reads, in the order its labels list them
    int (*stepCap)(const TechniqueSettings& sanitized);  // most steps (fetches) it may make
    unsigned structures;  // StructureFlags
    // Conservative: never returns a point past the first hit B along the ray (signed error <= the
    // final test's float rounding), at every setting; where its fetches run out it answers the
    // last point known above the relief, short of B. maxmip (exact patch tests over a max
    // pyramid) and distance (sphere steps by a lower bound, exact patch tests near the relief).
    // The fixed-step marches and relaxed cones trade this for speed: they can step over a sliver
    // of relief thinner than a step (tests/core/conservative_test.cpp, tests/gl/conservative_gpu_test.cpp).
    bool conservative = false;

    const SettingUse* use(const SettingInfo& s) const;
    bool reads(const SettingInfo& s) const { return use(s) != nullptr; }
};

// Whether `s.kind` reads heights filtered to the footprint: filter_reads on, for a technique that
// reads it (the variant bit PLAB_FILTERED_READS, the mip chain in its structures).
bool readsFilteredHeights(const TechniqueSettings& s);

// Every setting, in preset order (the reader's known keys, the writer's order).
std::span<const SettingInfo> techniqueSettings();
const SettingInfo* findSetting(std::string_view key);
// All ten techniques, index = id.
std::span<const TechniqueInfo> techniques();
// Null for a kind outside the enum.
const TechniqueInfo* findTechnique(TechniqueKind kind);

// A technique's step settings and their values, in the technique's order: what the bench sets,
// and what the editor's accuracy rows and the bench's tables name a setting by.
using SettingValues = std::vector<std::pair<const SettingInfo*, int>>;
SettingValues stepSettings(const TechniqueSettings& s);
// "max_steps=128,min_steps=32"; "" for none; a setting that is off at 0 is named only when on
// ("max_steps=128,min_steps=32,layers_per_px=2").
std::string settingsKey(const SettingValues& values);

}  // namespace plab
