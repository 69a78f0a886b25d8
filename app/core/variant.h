// Shader variants: the technique and the kept effects (core/effects.h) a program is compiled with,
// as a packed key (the renderer's program cache key) and as the define preamble, made by one
// function (variantDefines). Pure: the gl layer expands shaders with these defines.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/effects.h"
#include "core/preset.h"
#include "core/technique.h"
#include "core/technique_table.h"

namespace plab {

// Key bits (uint32_t):
// | bits  | field        | values                                                      |
// |-------|--------------|-------------------------------------------------------------|
// | 0-7   | technique    | TechniqueKind (0 flat .. 9 maxmip)                          |
// | 8-12  | effects      | bit 8 + Effect: lighting, self_shadow, silhouette_clip, depth_offset, lod_fade |
// | 13-14 | debug view   | DebugView: 0 none, 1 steps, 2 uv, 3 eye                     |
// | 15-16 | depth layout | DepthLayout: 0 any, 1 greater, 2 less (0 without depth_offset) |
// | 17    | normal map   | 1: lighting reads the scene's normal map (only with lighting) |
// | 18    | structures 2D| 1: PLAB_STRUCTURES_2D, no buffer texture or textureGather (the max pyramid in a 2D RG32F texture, patch corners by texelFetch: shaders/common/structures.glsl); plab export sets it for glsl-es, Renderer::setStructures2D draws it |
// | 19    | filtered reads | 1: height reads at the footprint's LOD (filter_reads; steep, pom, relief, secant) |
// | 20    | pow2 repeat  | 1: PLAB_POW2_REPEAT, maxmip's walk for a repeat map with power-of-two sides only (shaders/techniques/maxmip.glsl plabMaxmipWalkPow2; 0: only the general walk); set from the map by Renderer::setView, plab export and evaluateCases (pow2RepeatWalk) |
// Everything else in a scene (parameters, light, camera) is a uniform and shares the program.
struct ShaderVariant {
    TechniqueKind technique = TechniqueKind::Flat;
    EffectMask effects = 0;  // kept effects only
    DebugView debug = DebugView::None;
    DepthLayout depthLayout = DepthLayout::Any;
    bool normalMap = false;  // PLAB_NORMAL_MAP: lighting's normal from the normal map
    bool structures2D = false;  // PLAB_STRUCTURES_2D: structures read without buffer textures or gathers
    bool filteredReads = false;  // PLAB_FILTERED_READS: the height map's mip chain is bound and read
    bool pow2Repeat = false;  // PLAB_POW2_REPEAT: maxmip's power-of-two repeat walk (pow2RepeatWalk)

    bool has(Effect e) const { return (effects & effectBit(e)) != 0; }
    uint32_t key() const {
        const uint32_t layout = has(Effect::DepthOffset) ? uint32_t(depthLayout) : 0u;
        return (uint32_t(technique) & 0xffu) | ((effects & kAllEffects) << 8) | (uint32_t(debug) << 13) |
               (layout << 15) | (uint32_t(normalMap) << 17) | (uint32_t(structures2D) << 18) |
               (uint32_t(filteredReads) << 19) | (uint32_t(pow2Repeat) << 20);
    }
    static ShaderVariant fromKey(uint32_t key) {
        ShaderVariant v;
        v.technique = TechniqueKind(key & 0xffu);
        v.effects = (key >> 8) & kAllEffects;
        v.debug = DebugView((key >> 13) & 3u);
        v.depthLayout = DepthLayout((key >> 15) & 3u);
        v.normalMap = ((key >> 17) & 1u) != 0;
        v.structures2D = ((key >> 18) & 1u) != 0;
        v.filteredReads = ((key >> 19) & 1u) != 0;
        v.pow2Repeat = ((key >> 20) & 1u) != 0;
        return v;
    }
    std::vector<std::pair<std::string, std::string>> defines() const;
};

// THE preamble: PLAB_TECHNIQUE, every PLAB_EFFECT_* as 0 or 1, PLAB_DEBUG_VIEW (0-3),
// PLAB_NORMAL_MAP (0 or 1: shaders/effects/lighting.glsl), PLAB_STRUCTURES_2D (0 or 1:
// shaders/common/structures.glsl) and PLAB_DEPTH_LAYOUT (the qualifier parallax.frag's `layout(PLAB_DEPTH_LAYOUT) out float
// gl_FragDepth;` line declares, depth_any when depth_offset is not kept). expandShader puts these
// after #version and before `#line 1 1`, so messages keep the author's lines.
inline std::vector<std::pair<std::string, std::string>> variantDefines(const ShaderVariant& v) {
    std::vector<std::pair<std::string, std::string>> d;
    d.emplace_back("PLAB_TECHNIQUE", std::to_string(int(v.technique)));
    for (const EffectInfo& info : kEffectTable) d.emplace_back(info.define, v.has(info.effect) ? "1" : "0");
    d.emplace_back("PLAB_DEBUG_VIEW", std::to_string(kDebugViewTable[size_t(v.debug)].value));
    d.emplace_back("PLAB_NORMAL_MAP", v.normalMap ? "1" : "0");
    d.emplace_back("PLAB_STRUCTURES_2D", v.structures2D ? "1" : "0");
    d.emplace_back("PLAB_FILTERED_READS", v.filteredReads ? "1" : "0");
    d.emplace_back("PLAB_POW2_REPEAT", v.pow2Repeat ? "1" : "0");
    d.emplace_back("PLAB_DEPTH_LAYOUT",
                   depthLayoutQualifier(v.has(Effect::DepthOffset) ? v.depthLayout : DepthLayout::Any));
    return d;
}
inline std::vector<std::pair<std::string, std::string>> ShaderVariant::defines() const { return variantDefines(*this); }

inline ShaderVariant variantFor(TechniqueKind technique, const EffectSelection& selection) {
    ShaderVariant v;
    v.technique = technique;
    v.effects = selection.kept;
    v.debug = selection.debug;
    v.depthLayout = selection.has(Effect::DepthOffset) ? selection.depthLayout : DepthLayout::Any;
    v.normalMap = selection.normalMap && selection.has(Effect::Lighting);
    return v;
}

// The same for a technique's settings: also whether it reads heights filtered to the footprint
// (readsFilteredHeights, core/technique_table.h).
inline ShaderVariant variantFor(const TechniqueSettings& technique, const EffectSelection& selection) {
    const TechniqueSettings s = technique.sanitized();
    ShaderVariant v = variantFor(s.kind, selection);
    v.filteredReads = readsFilteredHeights(s);
    return v;
}

// Whether the variant for these parameters holds maxmip's power-of-two walk (PLAB_POW2_REPEAT):
// maxmip on a repeat-wrapped map whose sides are both powers of two, the test the shader's
// plabMaxmipPow2 makes on the same parameters. The map's size is known only once it is loaded, so
// the renderer and the exporter set the bit, not variantFor.
inline bool pow2RepeatWalk(TechniqueKind technique, Wrap wrap, int mapWidth, int mapHeight) {
    const auto pow2 = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
    return technique == TechniqueKind::Maxmip && wrap == Wrap::Repeat && pow2(mapWidth) && pow2(mapHeight);
}
inline bool pow2RepeatWalk(TechniqueKind technique, const TechniqueParams& p) {
    return pow2RepeatWalk(technique, p.wrapRepeat != 0 ? Wrap::Repeat : Wrap::Clamp, p.mapWidth, p.mapHeight);
}

// What the preset's scene can show (selectEffects), as the variant that renders it.
inline ShaderVariant variantForPreset(const Preset& preset) { return variantFor(preset.technique, selectEffects(preset)); }

// Every variant the filter can produce, for one technique or all (the glslang test compiles each):
// self_shadow only with lighting; a debug view without lighting/self_shadow; flat without
// depth_offset, lod_fade; each depth layout with depth_offset; the normal map with
// lighting, and each lit variant both with and without it.
std::vector<ShaderVariant> allVariants(TechniqueKind technique);
std::vector<ShaderVariant> allVariants();
bool isProducible(const ShaderVariant& v);  // the constraints above

}  // namespace plab
