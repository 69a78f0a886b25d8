// The effects a scene may call for (docs/design.md "Effects and variants"): one bit each, with
// its cost and when it can show, plus the debug views (an enum: one colour output, so at most one).
// The filter drops what cannot show in a scene and says why (Filament's filterVariant()). Pure:
// GLM + std, no GL.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/preset.h"
#include "core/technique.h"

namespace plab {

// Effect bits (ShaderVariant::key() bits 8-12, app/core/variant.h). Each is compiled into the
// fragment shader only when kept: `#if PLAB_EFFECT_<NAME>` in shaders/parallax.frag and the code in
// shaders/effects/<name>.glsl.
//
// | bit | name            | define                       | cost (per covered fragment)            |
// |-----|-----------------|------------------------------|----------------------------------------|
// |  0  | lighting        | PLAB_EFFECT_LIGHTING         | 1 gradient (or normal-map) fetch + Blinn-Phong ALU |
// |  1  | self_shadow     | PLAB_EFFECT_SELF_SHADOW      | up to kShadowStepsCap height fetches   |
// |  2  | silhouette_clip | PLAB_EFFECT_SILHOUETTE_CLIP  | a compare and discard                  |
// |  3  | depth_offset    | PLAB_EFFECT_DEPTH_OFFSET     | 1 height fetch, a matrix product; gl_FragDepth written (no early-z but the conservative layout) |
// |  4  | lod_fade        | PLAB_EFFECT_LOD_FADE         | derivatives + a mix; saves the march where faded out |
enum class Effect : uint8_t {
    // Blinn-Phong with the normal from the height map's gradient (what parallax.frag did before
    // effects: n = normalize(-s dh/du, -s dh/dv, 1) in texture space, at the technique's uv), or
    // with the scene's normal map there instead (EffectSelection::normalMap, core/normal_map.h).
    // Shows when the scene has a light and no debug view replaces the colour.
    Lighting = 0,
    // Soft self-shadowing (Tatarchuk 2006, "Dynamic parallax occlusion mapping with approximate soft
    // shadows", I3D): from the hit (uv, h(uv)) march toward the light in texture space through the
    // slab, kShadowSteps samples (hard cap kShadowStepsCap); the deepest penetration of the relief
    // above the light ray, weighted by closeness to the hit, darkens the lit term. Shows only on a
    // relief (s > 0, a technique that offsets: not `flat`) under a light, with lighting kept
    // (it scales the diffuse and specular terms and nothing else).
    SelfShadow = 1,
    // Discards fragments whose technique uv leaves [0, 1]^2, so the relief's silhouette shows at the
    // edge of a clamped map (Policarpo et al. 2005 clip this way). Shows only under `clamp` (under
    // `repeat` there is no edge), and only where some uv can leave the square: not when uv = To
    // (`flat` or s = 0) on a mesh whose uv stay inside [0, 1]^2.
    SilhouetteClip = 2,
    // Writes gl_FragDepth from the hit's depth along the view ray: z = s (h(uv) - r) texture units
    // below (z < 0) or above (z > 0) the polygon, moved along the eye ray. The relief lies in
    // z in [-s r, s (1 - r)], so r = 1 only ever pushes away from the eye (layout depth_greater),
    // r = 0 only toward it (depth_less), anything else either way (depth_any): the conservative
    // layout keeps the early depth test where the driver can use it. Shows in the depth target and
    // against other geometry; needs a hit depth (not `flat`, s > 0).
    DepthOffset = 3,
    // Fades the technique to `flat` beyond a mip level, as Tatarchuk's sample does: the level from
    // the uv derivatives in texels, lod = 0.5 log2(max(|d(uv W)/dx|^2, |d(uv W)/dy|^2)); uv =
    // mix(uv, To, clamp(lod - kLodFadeStartMip, 0, 1)) and the march is skipped where the fade is 1.
    // Changes the technique's uv by design. Shows where the map is minified past the start level;
    // not on `flat` or s = 0 (uv = To already).
    LodFade = 4,
};
inline constexpr int kEffectCount = 5;
using EffectMask = uint32_t;  // bit k = Effect(k)
constexpr EffectMask effectBit(Effect e) { return EffectMask(1u) << unsigned(e); }
inline constexpr EffectMask kAllEffects = (EffectMask(1u) << kEffectCount) - 1u;

// Debug views replace the colour output, so they are one enum (key bits 13-14). Each is free
// beside the technique (a colour from values the shader has).
//  - debug_steps: the technique's height fetches, 0 black .. maxSteps + refineSteps white (ramp).
//  - debug_uv:    fract(uv) as red/green, blue 0.
//  - debug_eye:   texture-space E as 0.5 E + 0.5.
// There is no `debug_error`: error is against the exact hit B, which only the CPU solver has
// (core/exact_hit.h); the editor draws error (and steps) heat maps from the float targets with
// core/heat_map.h. The preset reader refuses `debug_error` saying so.
enum class DebugView : uint8_t { None = 0, Steps = 1, Uv = 2, Eye = 3 };
inline constexpr int kDebugViewCount = 4;

// gl_FragDepth's conservative layout (key bits 15-16; only with depth_offset).
enum class DepthLayout : uint8_t { Any = 0, Greater = 1, Less = 2 };
DepthLayout depthLayoutFor(float referencePlane);  // Greater for r = 1, Less for r = 0, else Any
const char* depthLayoutQualifier(DepthLayout layout);  // "depth_any", ...

struct EffectInfo {
    Effect effect;
    const char* name;    // preset and CLI name
    const char* define;  // GLSL define, 0 or 1 in every variant
    const char* cost;
    const char* shows;   // when it can have a visible result
};
extern const std::array<EffectInfo, kEffectCount> kEffectTable;  // indexed by Effect
struct DebugViewInfo {
    DebugView view;
    const char* name;  // "" for None
    int value;         // PLAB_DEBUG_VIEW
};
extern const std::array<DebugViewInfo, kDebugViewCount> kDebugViewTable;  // indexed by DebugView

const char* effectName(Effect e);
const char* debugViewName(DebugView v);
std::optional<Effect> effectFromName(std::string_view name);
std::optional<DebugView> debugViewFromName(std::string_view name);  // "debug_steps" ...; not "" or None
// Every name a preset's "effects" may hold: the effects, then the debug views.
const std::vector<std::string_view>& effectNames();

// Self-shadow march (Tatarchuk 2006 uses 8 weighted samples): samples per fragment and its cap,
// mirrored as PLAB_SHADOW_STEPS_CAP in shaders/effects/self_shadow.glsl.
inline constexpr int kShadowSteps = 16;
inline constexpr int kShadowStepsCap = 64;
inline constexpr float kShadowSoftening = 6.0f;  // penetration (height units) to full shadow: 1/6
inline constexpr float kLodFadeStartMip = 1.5f;  // fade from this mip level over one level

// What a preset asks for, parsed: effect bits and at most one debug view.
struct EffectRequest {
    EffectMask effects = 0;
    DebugView debug = DebugView::None;
};
// Throws std::invalid_argument naming the offending entry (index and name) for an unknown name,
// `debug_error`, a repeated name, or a second debug view. The preset reader reports the same
// cases with the JSON path.
EffectRequest parseEffects(const std::vector<std::string>& names);
// Why a name cannot be used, or "" when it can be added to `sofar` (the names before it).
std::string effectNameProblem(std::string_view name, const std::vector<std::string>& sofar);

// What the filter looks at.
struct SceneFacts {
    TechniqueKind technique = TechniqueKind::Flat;
    bool hasLight = true;
    Wrap wrap = Wrap::Repeat;
    float heightScale = 0.0f;
    float referencePlane = 1.0f;
    bool meshUvInsideUnitSquare = true;  // every mesh uv in [0, 1]^2 (uv_scale <= 1, no offset)
    bool hasNormalMap = false;           // the preset names a "normal_map"
};
SceneFacts sceneFacts(const Preset& preset);

struct DroppedEffect {
    std::string name;    // effect or debug-view name
    std::string reason;  // one line: the rule that dropped it
};
struct EffectSelection {
    EffectMask kept = 0;
    DebugView debug = DebugView::None;
    DepthLayout depthLayout = DepthLayout::Any;  // meaningful when depth_offset is kept
    std::vector<DroppedEffect> dropped;          // in the order of the rules below
    // The lighting effect reads the scene's normal map instead of the height gradient. Only with
    // lighting kept: without it the map has no reader, and the variant holds no code for it (a
    // scene with a normal map whose lighting is dropped lists "normal_map" in `dropped`).
    bool normalMap = false;
    bool has(Effect e) const { return (kept & effectBit(e)) != 0; }
};
// Drops what cannot show in `scene` (filterVariant-like); each rule, in the order applied (and
// the order of `dropped`):
//  1. no light ("light": null)        -> lighting, self_shadow
//  2. s = 0 (technique not flat)      -> self_shadow, depth_offset, lod_fade (no relief)
//  3. a debug view                    -> lighting, self_shadow (the view replaces the colour)
//  4. technique `flat`                -> depth_offset, lod_fade (no relief hit: uv = To, z = 0;
//                                        lod_fade fades to flat). self_shadow stays: it shades from
//                                        the relief's height at To, which shows on a flat surface
//  5. lighting not kept               -> self_shadow (it scales the lit term only)
//  6. wrap `repeat`                   -> silhouette_clip (no edge to clip at)
//  7. uv = To (flat or s = 0) and the mesh uv inside [0, 1]^2 -> silhouette_clip (nothing leaves)
//  8. lighting not kept               -> normal_map (reported as dropped; only lighting reads it)
// Rules 3-5 are the variant rules (isProducible refuses a variant that breaks one).
// The projection needs no rule: depth_offset moves along the eye ray and lod_fade reads uv
// derivatives, both right for perspective and orthographic cameras.
EffectSelection filterEffects(const EffectRequest& request, const SceneFacts& scene);
EffectSelection selectEffects(const Preset& preset);  // parseEffects + sceneFacts + filterEffects

}  // namespace plab
