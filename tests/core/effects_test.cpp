// The effects model (core/effects.h, core/variant.h) with no GL: the table, name parsing and its
// refusals, every filter rule (table of scenes: what is dropped and why), the depth layout by r,
// the variant key (injective over every producible variant) and the define preamble.
#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/effects.h"
#include "core/variant.h"

namespace plab::test {
namespace {

TEST(Effects, TableIsIndexedByEffectAndNamesAreUnique) {
    std::set<std::string> names, defines;
    for (int k = 0; k < kEffectCount; ++k) {
        EXPECT_EQ(int(kEffectTable[size_t(k)].effect), k);
        names.insert(kEffectTable[size_t(k)].name);
        defines.insert(kEffectTable[size_t(k)].define);
        EXPECT_EQ(effectFromName(kEffectTable[size_t(k)].name), Effect(k));
    }
    for (int k = 1; k < kDebugViewCount; ++k) {
        names.insert(kDebugViewTable[size_t(k)].name);
        EXPECT_EQ(debugViewFromName(kDebugViewTable[size_t(k)].name), DebugView(k));
    }
    EXPECT_EQ(names.size(), size_t(kEffectCount + kDebugViewCount - 1));
    EXPECT_EQ(defines.size(), size_t(kEffectCount));
    EXPECT_EQ(effectNames().size(), names.size());
    EXPECT_FALSE(debugViewFromName(""));
    EXPECT_FALSE(effectFromName("debug_steps"));
}

TEST(Effects, ParseRefusesBadLists) {
    struct Case {
        std::vector<std::string> names;
        const char* message;  // substring; "" = accepted
    };
    const Case cases[] = {
        {{"lighting", "self_shadow", "debug_uv"}, ""},
        {{}, ""},
        {{"shadows"}, "effects[0]: unknown effect \"shadows\" (known: lighting, self_shadow"},
        {{"lighting", "lighting"}, "effects[1]: effect \"lighting\" is listed twice"},
        {{"debug_steps", "lod_fade", "debug_uv"}, "effects[2]: \"debug_uv\": only one debug view per scene"},
        {{"debug_error"}, "effects[0]: \"debug_error\" is not a GPU view"},
    };
    for (const Case& c : cases) {
        if (std::string(c.message).empty()) {
            EXPECT_NO_THROW(parseEffects(c.names));
            continue;
        }
        try {
            parseEffects(c.names);
            ADD_FAILURE() << "accepted: " << c.message;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
        }
    }
    const EffectRequest r = parseEffects({"lod_fade", "debug_eye", "lighting"});
    EXPECT_EQ(r.effects, effectBit(Effect::LodFade) | effectBit(Effect::Lighting));
    EXPECT_EQ(r.debug, DebugView::Eye);
}

SceneFacts pomScene() {
    SceneFacts f;
    f.technique = TechniqueKind::Pom;
    f.hasLight = true;
    f.wrap = Wrap::Clamp;
    f.heightScale = 0.06f;
    f.referencePlane = 1.0f;
    f.meshUvInsideUnitSquare = true;
    return f;
}

// Every rule of filterEffects, each with a scene where it (and only it) fires.
TEST(Effects, FilterRules) {
    const std::vector<std::string> all{"lighting", "self_shadow", "silhouette_clip", "depth_offset", "lod_fade"};
    struct Case {
        const char* name;
        SceneFacts scene;
        std::vector<std::string> request;
        std::vector<std::string> kept;
        std::vector<std::pair<std::string, std::string>> dropped;  // name, reason substring
    };
    SceneFacts noLight = pomScene(), flat = pomScene(), zero = pomScene(), repeat = pomScene(), flatOut = pomScene();
    noLight.hasLight = false;
    flat.technique = TechniqueKind::Flat;
    zero.heightScale = 0.0f;
    repeat.wrap = Wrap::Repeat;
    flatOut.technique = TechniqueKind::Flat;
    flatOut.meshUvInsideUnitSquare = false;
    SceneFacts flatZero = flat;
    flatZero.heightScale = 0.0f;
    flatZero.meshUvInsideUnitSquare = false;
    SceneFacts normal = pomScene(), normalNoLight = pomScene();
    normal.hasNormalMap = true;
    normalNoLight.hasNormalMap = true;
    normalNoLight.hasLight = false;
    const Case cases[] = {
        {"everything_shows", pomScene(), all, all, {}},
        {"no_light", noLight, all, {"silhouette_clip", "depth_offset", "lod_fade"},
         {{"lighting", "no light"}, {"self_shadow", "no light"}}},
        {"debug_view", pomScene(), {"lighting", "self_shadow", "debug_steps"}, {"debug_steps"},
         {{"lighting", "debug_steps replaces the colour"}, {"self_shadow", "debug_steps replaces the colour"}}},
        {"flat", flat, all, {"lighting", "self_shadow"},
         {{"depth_offset", "flat has no relief hit"},
          {"lod_fade", "what lod_fade fades to"}, {"silhouette_clip", "uv = To"}}},
        {"flat_mesh_uv_outside_keeps_clip", flatOut, {"silhouette_clip"}, {"silhouette_clip"}, {}},
        {"flat_at_zero_height_scale", flatZero, {"lighting", "self_shadow"}, {"lighting"},
         {{"self_shadow", "height_scale is 0"}}},
        {"zero_height_scale", zero, all, {"lighting"},
         {{"self_shadow", "height_scale is 0"}, {"depth_offset", "height_scale is 0"},
          {"lod_fade", "height_scale is 0"}, {"silhouette_clip", "uv = To"}}},
        {"shadow_without_lighting", pomScene(), {"self_shadow"}, {},
         {{"self_shadow", "lighting is not kept"}}},
        {"repeat", repeat, {"silhouette_clip", "lighting"}, {"lighting"},
         {{"silhouette_clip", "wrap is repeat"}}},
        {"normal_map_read_by_lighting", normal, {"lighting"}, {"lighting"}, {}},
        {"normal_map_without_lighting", normal, {"depth_offset"}, {"depth_offset"},
         {{"normal_map", "lighting is not kept"}}},
        {"normal_map_without_light", normalNoLight, {"lighting"}, {},
         {{"lighting", "no light"}, {"normal_map", "lighting is not kept"}}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const EffectSelection s = filterEffects(parseEffects(c.request), c.scene);
        EffectMask expected = 0;
        DebugView view = DebugView::None;
        for (const auto& k : c.kept) {
            if (auto e = effectFromName(k)) expected |= effectBit(*e);
            if (auto v = debugViewFromName(k)) view = *v;
        }
        EXPECT_EQ(s.kept, expected);
        EXPECT_EQ(s.debug, view);
        ASSERT_EQ(s.dropped.size(), c.dropped.size());
        for (size_t i = 0; i < c.dropped.size(); ++i) {
            EXPECT_EQ(s.dropped[i].name, c.dropped[i].first);
            EXPECT_NE(s.dropped[i].reason.find(c.dropped[i].second), std::string::npos) << s.dropped[i].reason;
        }
        // The normal map is in the variant exactly when the scene has one and lighting is kept.
        EXPECT_EQ(s.normalMap, c.scene.hasNormalMap && s.has(Effect::Lighting));
        EXPECT_EQ(variantFor(c.scene.technique, s).normalMap, s.normalMap);
        // What the filter keeps is always a producible variant.
        EXPECT_TRUE(isProducible(variantFor(c.scene.technique, s)));
    }
}

TEST(Effects, DepthLayoutFollowsTheReferencePlane) {
    // z = s (h - r), h in [0, 1]: r = 1 -> z <= 0 (away from the eye), r = 0 -> z >= 0.
    EXPECT_EQ(depthLayoutFor(1.0f), DepthLayout::Greater);
    EXPECT_EQ(depthLayoutFor(0.0f), DepthLayout::Less);
    EXPECT_EQ(depthLayoutFor(0.5f), DepthLayout::Any);
    EXPECT_EQ(depthLayoutFor(0.999f), DepthLayout::Any);
    SceneFacts f = pomScene();
    f.referencePlane = 0.0f;
    EXPECT_EQ(filterEffects(parseEffects({"depth_offset"}), f).depthLayout, DepthLayout::Less);
    EXPECT_EQ(filterEffects(parseEffects({"lighting"}), f).depthLayout, DepthLayout::Any);  // not kept
}

TEST(Effects, PresetSceneFacts) {
    Preset p;
    p.technique.kind = TechniqueKind::Relief;
    p.technique.heightScale = 0.05f;
    p.wrap = Wrap::Clamp;
    p.light.reset();
    p.mesh.uvScale = {2.0f, 1.0f};
    const SceneFacts f = sceneFacts(p);
    EXPECT_EQ(f.technique, TechniqueKind::Relief);
    EXPECT_FALSE(f.hasLight);
    EXPECT_EQ(f.wrap, Wrap::Clamp);
    EXPECT_FALSE(f.meshUvInsideUnitSquare);
    p.mesh.uvScale = {1.0f, 1.0f};
    EXPECT_TRUE(sceneFacts(p).meshUvInsideUnitSquare);
    p.mesh.uvOffset = {0.25f, 0.0f};
    EXPECT_FALSE(sceneFacts(p).meshUvInsideUnitSquare);
}

TEST(Variant, KeyIsInjectiveAndRoundTrips) {
    const std::vector<ShaderVariant> all = allVariants();
    std::set<uint32_t> keys;
    for (const ShaderVariant& v : all) {
        EXPECT_TRUE(keys.insert(v.key()).second) << "duplicate key " << v.key();
        const ShaderVariant back = ShaderVariant::fromKey(v.key());
        EXPECT_EQ(back.key(), v.key());
        EXPECT_EQ(back.technique, v.technique);
        EXPECT_EQ(back.effects, v.effects);
        EXPECT_EQ(back.debug, v.debug);
    }
    // 9 relief techniques x (96 + 32 lit variants with a normal map) + flat x (12 + 4: lighting
    // with or without self_shadow, or neither, or a debug view, each with or without
    // silhouette_clip; the lit ones also with a normal map) (core/variant.h's constraints), and the
    // four marches' 128 again with filtered reads.
    EXPECT_EQ(all.size(), 9u * 128u + 16u + 4u * 128u);
    for (const ShaderVariant& v : all) {
        TechniqueSettings s;
        s.kind = v.technique;
        s.filterReads = 1;
        if (v.filteredReads) EXPECT_TRUE(readsFilteredHeights(s)) << v.key();
    }
    for (const ShaderVariant& v : all) EXPECT_FALSE(v.normalMap && !v.has(Effect::Lighting)) << v.key();
    ShaderVariant v;
    v.technique = TechniqueKind::Pom;
    v.effects = effectBit(Effect::Lighting) | effectBit(Effect::DepthOffset);
    v.depthLayout = DepthLayout::Less;
    EXPECT_EQ(v.key(), 4u | (0x9u << 8) | (2u << 15));
    v.normalMap = true;
    EXPECT_EQ(v.key(), 4u | (0x9u << 8) | (2u << 15) | (1u << 17));
    EXPECT_TRUE(ShaderVariant::fromKey(v.key()).normalMap);
}

TEST(Variant, DefinesNameEveryEffectOnceAndTheDepthLayout) {
    ShaderVariant v;
    v.technique = TechniqueKind::Relief;
    v.effects = effectBit(Effect::SelfShadow) | effectBit(Effect::Lighting) | effectBit(Effect::DepthOffset);
    v.depthLayout = DepthLayout::Greater;
    const auto d = v.defines();
    auto value = [&](const std::string& name) {
        int count = 0;
        std::string out;
        for (const auto& [n, val] : d)
            if (n == name) ++count, out = val;
        EXPECT_EQ(count, 1) << name;
        return out;
    };
    EXPECT_EQ(value("PLAB_TECHNIQUE"), "5");
    EXPECT_EQ(value("PLAB_EFFECT_LIGHTING"), "1");
    EXPECT_EQ(value("PLAB_EFFECT_SELF_SHADOW"), "1");
    EXPECT_EQ(value("PLAB_EFFECT_SILHOUETTE_CLIP"), "0");
    EXPECT_EQ(value("PLAB_EFFECT_DEPTH_OFFSET"), "1");
    EXPECT_EQ(value("PLAB_EFFECT_LOD_FADE"), "0");
    EXPECT_EQ(value("PLAB_DEBUG_VIEW"), "0");
    EXPECT_EQ(value("PLAB_DEPTH_LAYOUT"), "depth_greater");
    EXPECT_EQ(value("PLAB_NORMAL_MAP"), "0");
    v.normalMap = true;
    int normalMapDefines = 0;
    for (const auto& [name, val] : v.defines())
        if (name == "PLAB_NORMAL_MAP") {
            EXPECT_EQ(val, "1");
            ++normalMapDefines;
        }
    EXPECT_EQ(normalMapDefines, 1);
    v.effects = 0;  // the layout stays depth_any without depth_offset, whatever depthLayout says
    EXPECT_EQ(v.defines().back().second, "depth_any");
}

TEST(Variant, ProducibleMatchesTheFilter) {
    // Every request on every kind of scene gives a producible variant, and every producible
    // variant is given by some scene: the glslang test's list is exactly what can be rendered.
    std::set<uint32_t> reached;
    for (int t = 0; t < kTechniqueCount; ++t)
        for (EffectMask m = 0; m <= kAllEffects; ++m)
            for (int d = 0; d < kDebugViewCount; ++d)
                for (float r : {0.0f, 0.5f, 1.0f, 2.0f})
                    for (bool normalMap : {false, true}) {
                        SceneFacts f = pomScene();
                        f.hasNormalMap = normalMap;
                        f.meshUvInsideUnitSquare = r > 1.0f;  // 2: uv inside, r = 1
                        f.technique = TechniqueKind(t);
                        f.referencePlane = std::min(r, 1.0f);
                        EffectRequest req{m, DebugView(d)};
                        for (int filter : {0, 1}) {  // filter_reads, which only the marches read
                            TechniqueSettings s;
                            s.kind = f.technique;
                            s.filterReads = filter;
                            const ShaderVariant v = variantFor(s, filterEffects(req, f));
                            EXPECT_TRUE(isProducible(v));
                            reached.insert(v.key());
                        }
                    }
    EXPECT_EQ(reached.size(), allVariants().size());
}

}  // namespace
}  // namespace plab::test
