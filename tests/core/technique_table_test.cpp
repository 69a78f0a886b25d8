// The technique table (core/technique_table.h) against what it describes: its ids are the enum's
// (and so the GLSL's, technique_test.cpp), every TechniqueSettings field is one of its settings,
// each technique reads exactly the settings it lists (changing any other leaves every answer as it
// was; changing a listed one changes some), the bench's sweep covers every step setting, and the
// shared GLSL keeps to float literals (what -Werror=double-promotion cannot see).
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/generators.h"
#include "core/technique.h"
#include "core/technique_table.h"

// The shared GLSL's own macros stay in the twin's translation unit (app/core/technique.cpp): the
// headers above, technique_params.h among them, bring none of them here.
#if defined(PLAB_TECH_FLAT) || defined(PLAB_MAX_STEPS_CAP) || defined(PLAB_MIN_EZ) || defined(PLAB_OUT) || \
    defined(PLAB_RECORD)
#error "a #define of the shared GLSL leaks out of the twin's translation unit"
#endif

namespace plab {
namespace {

TEST(TechniqueTable, IdsNamesAndSettingsAreConsistent) {
    ASSERT_EQ(int(techniques().size()), kTechniqueCount);
    std::set<std::string> names;
    for (int k = 0; k < kTechniqueCount; ++k) {
        const TechniqueInfo& t = techniques()[size_t(k)];
        EXPECT_EQ(int(t.kind), k) << t.name;
        EXPECT_EQ(findTechnique(t.kind), &t);
        EXPECT_TRUE(names.insert(t.name).second) << t.name;
        EXPECT_NE(t.stepCap, nullptr) << t.name;
        for (const SettingUse& u : t.settings) {
            ASSERT_NE(u.setting, nullptr) << t.name;
            EXPECT_EQ(t.use(*u.setting), &u) << t.name << " lists " << u.setting->key << " twice";
        }
    }
    EXPECT_EQ(findTechnique(TechniqueKind(kTechniqueCount)), nullptr);
    std::set<std::string> keys;
    for (const SettingInfo& s : techniqueSettings()) {
        EXPECT_TRUE(keys.insert(s.key).second) << s.key;
        EXPECT_EQ(findSetting(s.key), &s);
        EXPECT_STREQ(s.key, s.range.key) << "the key is the range's (core/limits.h)";
        const int fields = (s.floatField != nullptr) + (s.intField != nullptr);
        EXPECT_EQ(fields, 1) << s.key;
        EXPECT_EQ(s.floatField != nullptr, s.type == SettingType::Float) << s.key;
        EXPECT_TRUE(s.range.contains(s.defaultValue())) << s.key;
        EXPECT_TRUE(s.label && *s.label && s.doc && *s.doc) << s.key;
    }
    EXPECT_EQ(findSetting("bogus"), nullptr);
    // Every field of TechniqueSettings but `kind` is a setting of the table: a new field without a
    // row changes the size and fails here.
    size_t bytes = sizeof(TechniqueKind);
    for (const SettingInfo& s : techniqueSettings())
        bytes += s.type == SettingType::Float ? sizeof(float) : sizeof(int);
    EXPECT_EQ(sizeof(TechniqueSettings), bytes);
}

// The documented defaults (docs/presets.md), read from TechniqueSettings through the table.
TEST(TechniqueTable, DefaultsAndPresetOrder) {
    const std::vector<std::pair<std::string, double>> expected = {
        {"height_scale", double(0.05f)}, {"reference_plane", 1.0}, {"min_steps", 8},        {"max_steps", 32},
        {"refine_steps", 6},             {"cone_steps", 32},       {"distance_steps", 32}, {"distance_layers", 16},
        {"maxmip_steps", 512},           {"layers_per_px", 0},          {"maxmip_lod_px", 0},
        {"filter_reads", 0}};
    ASSERT_EQ(techniqueSettings().size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(techniqueSettings()[i].key, expected[i].first);
        EXPECT_EQ(techniqueSettings()[i].defaultValue(), expected[i].second) << expected[i].first;
    }
    EXPECT_EQ(findSetting("max_steps")->option(), "--max-steps");
}

TEST(TechniqueTable, SanitizedClampsEverySetting) {
    TechniqueSettings t;
    for (const SettingInfo& s : techniqueSettings()) s.set(t, s.range.max + 1000.0);
    t.heightScale = NAN;
    const TechniqueSettings c = t.sanitized();
    for (const SettingInfo& s : techniqueSettings()) {
        const bool nan = s.key == std::string("height_scale");  // non-finite: the default
        EXPECT_EQ(s.get(c), nan ? s.defaultValue() : s.range.max) << s.key;
    }
}

TEST(TechniqueTable, StepCaps) {
    TechniqueSettings t;
    t.minSteps = 40, t.maxSteps = 20, t.refineSteps = 5, t.coneSteps = 7, t.distanceSteps = 9, t.maxmipSteps = 100;
    const std::vector<std::pair<TechniqueKind, int>> caps = {
        {TechniqueKind::Flat, 0},   {TechniqueKind::Parallax, 1}, {TechniqueKind::OffsetLimited, 1},
        {TechniqueKind::Steep, 21}, {TechniqueKind::Pom, 41},     {TechniqueKind::Relief, 26},
        {TechniqueKind::Secant, 26}, {TechniqueKind::Cone, 12},   {TechniqueKind::Distance, 14},
        {TechniqueKind::Maxmip, 100}};
    for (const auto& [kind, cap] : caps) {
        t.kind = kind;
        EXPECT_EQ(stepCap(t), cap) << techniqueName(kind);
    }
    t.kind = TechniqueKind(kTechniqueCount);
    EXPECT_EQ(stepCap(t), 0);
    EXPECT_FALSE(needsResources(TechniqueKind::Pom));
    for (TechniqueKind k : {TechniqueKind::Cone, TechniqueKind::Distance, TechniqueKind::Maxmip}) EXPECT_TRUE(needsResources(k));
}

TEST(TechniqueTable, EveryStepSettingIsSweptOrDerived) {
    for (const TechniqueInfo& t : techniques())
        for (const SettingUse& u : t.settings) {
            const bool steps = u.setting->role == SettingRole::Steps;
            if (!steps || u.derive) {
                EXPECT_TRUE(u.sweep.empty() && u.quickSweep.empty()) << t.name << " " << u.setting->key;
                continue;
            }
            EXPECT_FALSE(u.sweep.empty()) << t.name << " " << u.setting->key;
            EXPECT_FALSE(u.quickSweep.empty()) << t.name << " " << u.setting->key;
            for (const auto* list : {&u.sweep, &u.quickSweep})
                for (int v : *list) EXPECT_TRUE(u.setting->range.contains(v)) << t.name << " " << u.setting->key << " " << v;
        }
}

TEST(TechniqueTable, SettingsKeyNamesTheStepSettingsInTheTechniquesOrder) {
    TechniqueSettings t;
    t.kind = TechniqueKind::Pom;
    EXPECT_EQ(settingsKey(stepSettings(t)), "max_steps=32,min_steps=8");
    t.kind = TechniqueKind::Steep;
    EXPECT_EQ(settingsKey(stepSettings(t)), "max_steps=32");
    t.kind = TechniqueKind::Cone;
    EXPECT_EQ(settingsKey(stepSettings(t)), "cone_steps=32,refine_steps=6");
    t.kind = TechniqueKind::Distance;
    EXPECT_EQ(settingsKey(stepSettings(t)), "distance_steps=32,refine_steps=6");
    t.kind = TechniqueKind::Parallax;
    EXPECT_EQ(settingsKey(stepSettings(t)), "");
}

// Each technique reads the settings it lists and no other: over a spread of rays, changing a
// setting it does not list leaves every uv and step count bit for bit; changing one it lists
// changes at least one.
TEST(TechniqueTable, EachTechniqueReadsExactlyTheSettingsItLists) {
    // Smooth noise and bricks with vertical edges (where a cone step lands below the relief, so
    // that cone's binary search runs).
    std::vector<HeightMap> maps;
    for (const char* generator : {"noise", "bricks"}) {
        GeneratorSpec spec;
        spec.name = generator;
        spec.width = spec.height = 64;
        maps.push_back(generateHeightMap(spec));
    }
    std::vector<std::pair<glm::vec2, glm::vec3>> rays;
    for (int i = 0; i < 24; ++i) {
        const double el = 0.2 + 1.2 * (i % 6) / 5.0, az = 0.9 + 0.7 * i;
        rays.push_back({{0.13f + 0.037f * float(i), 0.71f - 0.029f * float(i)},
                        {float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)), float(std::sin(el))}});
    }
    // Every ray with a footprint of 2 texels a pixel, which the footprint limits read.
    const glm::vec4 footprint(2.0f / 64.0f, 0.0f, 0.0f, 2.0f / 64.0f);
    // Another valid value for each setting, far enough from the default to change an answer.
    auto changed = [](const SettingInfo& s, TechniqueSettings t) {
        const std::string key = s.key;
        if (key == "height_scale") t.heightScale = 0.09f;
        else if (key == "reference_plane") t.referencePlane = 0.4f;
        else if (key == "distance_layers") t.distanceLayers = 4;
        // maxmip_steps: fewer than some of these rays need (9 no longer was once the walk climbed less)
        else if (key == "maxmip_steps") t.maxmipSteps = 4;
        else s.set(t, s.key == std::string("refine_steps") ? 1 : 3);
        return t;
    };
    for (const TechniqueInfo& info : techniques())
        for (const SettingInfo& s : techniqueSettings()) {
            TechniqueSettings base;  // few steps, so that refinement always has work left
            base.kind = info.kind;
            base.minSteps = base.maxSteps = base.coneSteps = base.distanceSteps = 6;
            const TechniqueSettings other = changed(s, base);
            ASSERT_FALSE(base == other) << s.key;
            int differing = 0;
            for (const HeightMap& map : maps)
                for (const auto& [To, E] : rays) {
                    const TechniqueResources ra = techniqueResources(base, map, Wrap::Repeat);
                    const TechniqueResources rb = techniqueResources(other, map, Wrap::Repeat);
                    const TechniqueResult a = runTechnique(base, map, Wrap::Repeat, To, E, ra, footprint);
                    const TechniqueResult b = runTechnique(other, map, Wrap::Repeat, To, E, rb, footprint);
                    differing += a.uv != b.uv || a.steps != b.steps;
                }
            if (info.reads(s)) EXPECT_GT(differing, 0) << info.name << " lists " << s.key << " but ignores it";
            else EXPECT_EQ(differing, 0) << info.name << " reads " << s.key << ", which it does not list";
        }
}

// Float literals in the shared GLSL carry `f` (common.glsl's rule): compiled as C++ an unsuffixed
// one is a double. -Werror=double-promotion (app/core/CMakeLists.txt) catches it in arithmetic
// with a float; this catches the rest (`return 0.5;`, an argument, an initialiser).
TEST(TechniqueTable, SharedGlslFloatLiteralsCarryF) {
    namespace fs = std::filesystem;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(fs::path(PLAB_SOURCE_DIR) / "shaders/techniques"))
        if (e.path().extension() == ".glsl") files.push_back(e.path());
    files.push_back(fs::path(PLAB_SOURCE_DIR) / "shaders/common/texture_space.glsl");
    ASSERT_GE(files.size(), 8u);
    for (const fs::path& file : files) {
        std::ifstream in(file);
        ASSERT_TRUE(in.good()) << file;
        std::string line;
        for (int n = 1; std::getline(in, line); ++n) {
            if (const size_t c = line.find("//"); c != std::string::npos) line.resize(c);
            for (size_t i = 0; i < line.size();) {
                const char ch = line[i];
                if (std::isalpha(static_cast<unsigned char>(ch)) || ch == '_') {  // an identifier: skip
                    while (i < line.size() && (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_')) ++i;
                    continue;
                }
                const bool number = std::isdigit(static_cast<unsigned char>(ch)) ||
                                    (ch == '.' && i + 1 < line.size() && std::isdigit(static_cast<unsigned char>(line[i + 1])));
                if (!number) {
                    ++i;
                    continue;
                }
                const size_t start = i;
                bool floating = false;
                while (i < line.size() && (std::isdigit(static_cast<unsigned char>(line[i])) || line[i] == '.')) floating |= line[i++] == '.';
                if (i < line.size() && (line[i] == 'e' || line[i] == 'E')) {
                    floating = true;
                    ++i;
                    if (i < line.size() && (line[i] == '+' || line[i] == '-')) ++i;
                    while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
                }
                const bool suffixed = i < line.size() && (line[i] == 'f' || line[i] == 'F');
                EXPECT_TRUE(!floating || suffixed) << file.filename().string() << ":" << n << ": "
                                                   << line.substr(start, i - start) << " has no f";
                if (suffixed) ++i;
            }
        }
    }
}

}  // namespace
}  // namespace plab
