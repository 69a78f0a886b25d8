// The effects table, name parsing and the filter that drops effects a scene cannot show
// (documented rule by rule in core/effects.h). Pure: no GL, no files.
#include "core/effects.h"

#include <algorithm>
#include <stdexcept>

#include <glm/common.hpp>

#include "core/limits.h"
#include "core/mesh.h"
#include "core/technique_table.h"
#include "core/variant.h"

namespace plab {

const std::array<EffectInfo, kEffectCount> kEffectTable = {{
    {Effect::Lighting, "lighting", "PLAB_EFFECT_LIGHTING", "1 gradient (or normal-map) fetch + Blinn-Phong",
     "a light exists and no debug view replaces the colour"},
    {Effect::SelfShadow, "self_shadow", "PLAB_EFFECT_SELF_SHADOW", "up to 64 height fetches (16 by default)",
     "lighting kept, s > 0, a technique that offsets (not flat)"},
    {Effect::SilhouetteClip, "silhouette_clip", "PLAB_EFFECT_SILHOUETTE_CLIP", "a compare and discard",
     "wrap clamp, and uv can leave [0,1]^2"},
    {Effect::DepthOffset, "depth_offset", "PLAB_EFFECT_DEPTH_OFFSET", "1 height fetch + a projection",
     "s > 0 and a technique with a hit (not flat); in the depth target"},
    {Effect::LodFade, "lod_fade", "PLAB_EFFECT_LOD_FADE", "uv derivatives + a mix (saves the march when faded)",
     "s > 0, not flat, map minified past mip 1.5"},
}};

const std::array<DebugViewInfo, kDebugViewCount> kDebugViewTable = {{
    {DebugView::None, "", 0},
    {DebugView::Steps, "debug_steps", 1},
    {DebugView::Uv, "debug_uv", 2},
    {DebugView::Eye, "debug_eye", 3},
}};

DepthLayout depthLayoutFor(float referencePlane) {
    // z = s (h - r) with h in [0, 1]: r = 1 gives z <= 0 (into the polygon, away from the eye,
    // window depth grows); r = 0 gives z >= 0 (toward the eye, depth shrinks).
    if (referencePlane >= 1.0f) return DepthLayout::Greater;
    if (referencePlane <= 0.0f) return DepthLayout::Less;
    return DepthLayout::Any;
}

const char* depthLayoutQualifier(DepthLayout layout) {
    switch (layout) {
    case DepthLayout::Greater: return "depth_greater";
    case DepthLayout::Less: return "depth_less";
    case DepthLayout::Any: break;
    }
    return "depth_any";
}

const char* effectName(Effect e) { return kEffectTable[size_t(e)].name; }
const char* debugViewName(DebugView v) { return kDebugViewTable[size_t(v)].name; }

std::optional<Effect> effectFromName(std::string_view name) {
    for (const EffectInfo& info : kEffectTable)
        if (name == info.name) return info.effect;
    return std::nullopt;
}

std::optional<DebugView> debugViewFromName(std::string_view name) {
    for (const DebugViewInfo& info : kDebugViewTable)
        if (info.view != DebugView::None && name == info.name) return info.view;
    return std::nullopt;
}

const std::vector<std::string_view>& effectNames() {
    static const std::vector<std::string_view> names = [] {
        std::vector<std::string_view> n;
        for (const EffectInfo& info : kEffectTable) n.emplace_back(info.name);
        for (const DebugViewInfo& info : kDebugViewTable)
            if (info.view != DebugView::None) n.emplace_back(info.name);
        return n;
    }();
    return names;
}

std::string effectNameProblem(std::string_view name, const std::vector<std::string>& sofar) {
    if (name == "debug_error")
        return "\"debug_error\" is not a GPU view: error needs the exact hit B, which only the CPU solver has "
               "(the editor's error heat map, core/heat_map.h, shows it); use debug_steps, debug_uv or debug_eye";
    if (!effectFromName(name) && !debugViewFromName(name)) {
        std::string known;
        for (std::string_view n : effectNames()) {
            if (!known.empty()) known += ", ";
            known.append(n);
        }
        return "unknown effect \"" + std::string(name) + "\" (known: " + known + ")";
    }
    if (std::find(sofar.begin(), sofar.end(), name) != sofar.end())
        return "effect \"" + std::string(name) + "\" is listed twice";
    if (debugViewFromName(name))
        for (const std::string& other : sofar)
            if (debugViewFromName(other)) {
                std::string message(1, '"');  // built by appending: GCC 12 warns (-Wrestrict) on "x" + s
                message.append(name).append("\": only one debug view per scene (already \"").append(other).append("\")");
                return message;
            }
    return {};
}

EffectRequest parseEffects(const std::vector<std::string>& names) {
    EffectRequest request;
    std::vector<std::string> sofar;
    for (size_t i = 0; i < names.size(); ++i) {
        if (std::string problem = effectNameProblem(names[i], sofar); !problem.empty())
            throw std::invalid_argument("effects[" + std::to_string(i) + "]: " + problem);
        if (auto e = effectFromName(names[i]))
            request.effects |= effectBit(*e);
        else
            request.debug = *debugViewFromName(names[i]);
        sofar.push_back(names[i]);
    }
    return request;
}

SceneFacts sceneFacts(const Preset& preset) {
    const TechniqueSettings t = preset.technique.sanitized();
    SceneFacts f;
    f.technique = t.kind;
    f.hasLight = preset.light.has_value();
    f.wrap = preset.wrap;
    f.heightScale = t.heightScale;
    f.referencePlane = t.referencePlane;
    // The mesh's uv = base * uvScale + uvOffset with base in [0, 1]^2 (core/mesh.cpp); a file's
    // base is the range of its own uv (a file named but not loaded counts as outside).
    glm::vec2 baseLo(0.0f), baseHi(1.0f);
    if (preset.mesh.file) {
        baseLo = glm::vec2(-1.0f);
        if (preset.mesh.fileMesh && !preset.mesh.fileMesh->vertices.empty()) {
            baseLo = baseHi = preset.mesh.fileMesh->vertices[0].uv;
            for (const Vertex& v : preset.mesh.fileMesh->vertices) {
                baseLo = glm::min(baseLo, v.uv);
                baseHi = glm::max(baseHi, v.uv);
            }
        }
    }
    const glm::vec2 a = baseLo * preset.mesh.uvScale + preset.mesh.uvOffset;
    const glm::vec2 b = baseHi * preset.mesh.uvScale + preset.mesh.uvOffset;
    const glm::vec2 lo = glm::min(a, b), hi = glm::max(a, b);
    f.meshUvInsideUnitSquare = lo.x >= 0.0f && lo.y >= 0.0f && hi.x <= 1.0f && hi.y <= 1.0f;
    f.hasNormalMap = preset.normalMap.has_value();
    return f;
}

namespace {

// The rules that hold whatever the scene: what a variant's own technique and debug view leave no
// room for. filterEffects drops by them (saying why) and isProducible refuses a variant that breaks
// one, so the two cannot disagree. `drop(effect, reason)` is called for each effect still in `kept`
// that a rule removes, in order, and takes it out of `kept`.
template <class Drop>
void applyVariantRules(TechniqueKind technique, DebugView debug, EffectMask& kept, Drop&& drop) {
    auto rule = [&](Effect e, const std::string& reason) {
        if ((kept & effectBit(e)) == 0) return;
        kept &= ~effectBit(e);
        drop(e, reason);
    };
    if (debug != DebugView::None) {
        const std::string why = std::string("the debug view ") + debugViewName(debug) + " replaces the colour";
        rule(Effect::Lighting, why);
        rule(Effect::SelfShadow, why);
    }
    if (technique == TechniqueKind::Flat) {
        // self_shadow stays: it shades from the relief's height at uv = To (shadows on a
        // bump-lit flat surface), which shows (tests/gl/variants_test.cpp forces it in to see).
        const std::string why = "technique flat has no relief hit (uv = To, depth 0)";
        rule(Effect::DepthOffset, why);
        rule(Effect::LodFade, "technique flat is what lod_fade fades to");
    }
    if ((kept & effectBit(Effect::Lighting)) == 0)
        rule(Effect::SelfShadow, "lighting is not kept (self_shadow darkens the lit term only)");
}

}  // namespace

EffectSelection filterEffects(const EffectRequest& request, const SceneFacts& scene) {
    EffectSelection s;
    s.kept = request.effects & kAllEffects;
    s.debug = request.debug;
    auto dropped = [&](Effect e, const std::string& reason) { s.dropped.push_back({effectName(e), reason}); };
    auto drop = [&](Effect e, const std::string& reason) {
        if (!s.has(e)) return;
        s.kept &= ~effectBit(e);
        dropped(e, reason);
    };
    // What this scene leaves no room for.
    const bool flat = scene.technique == TechniqueKind::Flat;
    const bool noRelief = !(scene.heightScale > 0.0f);
    if (!scene.hasLight) {
        drop(Effect::Lighting, "the scene has no light (\"light\": null)");
        drop(Effect::SelfShadow, "the scene has no light (\"light\": null)");
    }
    if (noRelief) {
        const std::string why = "height_scale is 0: there is no relief";
        drop(Effect::SelfShadow, why);  // flat too: its shadow needs relief as well
        if (!flat) {  // flat's own rule drops these two with its reason
            drop(Effect::DepthOffset, why);
            drop(Effect::LodFade, why);
        }
    }
    // What no variant of this technique and debug view could show.
    applyVariantRules(scene.technique, s.debug, s.kept, dropped);
    if (scene.wrap == Wrap::Repeat)
        drop(Effect::SilhouetteClip, "wrap is repeat: uv never leave the map (no edge to clip at)");
    if ((flat || noRelief) && scene.meshUvInsideUnitSquare)
        drop(Effect::SilhouetteClip, "uv = To (flat or height_scale 0) and the mesh's uv lie in [0,1]^2");
    if (s.has(Effect::DepthOffset)) s.depthLayout = depthLayoutFor(scene.referencePlane);
    if (scene.hasNormalMap) {
        s.normalMap = s.has(Effect::Lighting);
        if (!s.normalMap)
            s.dropped.push_back({"normal_map", "lighting is not kept (only lighting reads the normal map)"});
    }
    return s;
}

EffectSelection selectEffects(const Preset& preset) {
    return filterEffects(parseEffects(preset.effects), sceneFacts(preset));
}

bool isProducible(const ShaderVariant& v) {
    if (int(v.technique) < 0 || int(v.technique) >= kTechniqueCount) return false;
    if (v.filteredReads) {
        TechniqueSettings s;
        s.kind = v.technique;
        s.filterReads = 1;
        if (!readsFilteredHeights(s)) return false;
    }
    if ((v.effects & ~kAllEffects) != 0) return false;
    if (!v.has(Effect::DepthOffset) && v.depthLayout != DepthLayout::Any) return false;
    if (v.normalMap && !v.has(Effect::Lighting)) return false;
    bool breaksARule = false;
    EffectMask kept = v.effects;
    applyVariantRules(v.technique, v.debug, kept, [&](Effect, const std::string&) { breaksARule = true; });
    return !breaksARule;
}

std::vector<ShaderVariant> allVariants(TechniqueKind technique) {
    std::vector<ShaderVariant> out;
    for (EffectMask m = 0; m <= kAllEffects; ++m)
        for (int d = 0; d < kDebugViewCount; ++d)
            for (int layout = 0; layout < 3; ++layout)
                for (bool normalMap : {false, true})
                    for (bool filtered : {false, true}) {
                        ShaderVariant v;
                        v.technique = technique;
                        v.effects = m;
                        v.debug = DebugView(d);
                        v.depthLayout = DepthLayout(layout);
                        v.normalMap = normalMap;
                        v.filteredReads = filtered;
                        if (isProducible(v)) out.push_back(v);
                    }
    return out;
}

std::vector<ShaderVariant> allVariants() {
    std::vector<ShaderVariant> out;
    for (int t = 0; t < kTechniqueCount; ++t) {
        const auto some = allVariants(TechniqueKind(t));
        out.insert(out.end(), some.begin(), some.end());
    }
    return out;
}

}  // namespace plab
