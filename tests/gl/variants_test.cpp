// Effect-driven variants on the driver (OSMesa llvmpipe): a covering subset of variants (every pair
// of effect values with every technique) compiles and links; a scene without a light links a
// program with no light or shadow uniforms; an effect the filter drops leaves the picture identical;
// each kept effect does what core/effects.h says (and never changes the technique's uv, except
// silhouette_clip's discards and lod_fade's fade).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "core/generators.h"
#include "core/variant.h"
#include "gl/program.h"
#include "gl/shader_source.h"
#include "gl_fixture.h"

namespace plab::test {
namespace {

std::string shaderRoot() { return std::string(PLAB_SOURCE_DIR) + "/shaders"; }

// Factor values of a variant: (factor, value) for lighting, self_shadow, clip, lod (0/1), depth
// (0 off, 1 + layout) and the debug view.
std::vector<std::pair<int, int>> factorValues(const ShaderVariant& v) {
    return {{0, v.has(Effect::Lighting)},
            {1, v.has(Effect::SelfShadow)},
            {2, v.has(Effect::SilhouetteClip)},
            {3, v.has(Effect::DepthOffset) ? 1 + int(v.depthLayout) : 0},
            {4, v.has(Effect::LodFade)},
            {5, int(v.debug)}};
}
using ValuePair = std::pair<std::pair<int, int>, std::pair<int, int>>;
std::set<ValuePair> pairsOf(const ShaderVariant& v) {
    const auto f = factorValues(v);
    std::set<ValuePair> out;
    for (size_t i = 0; i < f.size(); ++i)
        for (size_t j = i + 1; j < f.size(); ++j) out.insert({f[i], f[j]});
    return out;
}

// Greedy strength-2 covering of one technique's producible variants: every pair of factor values
// that some variant has is in at least one chosen variant.
std::vector<ShaderVariant> coveringSubset(TechniqueKind technique) {
    const std::vector<ShaderVariant> all = allVariants(technique);
    std::set<ValuePair> uncovered;
    for (const auto& v : all)
        for (const auto& p : pairsOf(v)) uncovered.insert(p);
    std::vector<ShaderVariant> chosen;
    while (!uncovered.empty()) {
        size_t best = 0, bestGain = 0;
        for (size_t k = 0; k < all.size(); ++k) {
            size_t gain = 0;
            for (const auto& p : pairsOf(all[k])) gain += uncovered.count(p);
            if (gain > bestGain) best = k, bestGain = gain;
        }
        for (const auto& p : pairsOf(all[best])) uncovered.erase(p);
        chosen.push_back(all[best]);
    }
    return chosen;
}

// Budget: about a minute on llvmpipe (2 cores); count and time printed, not asserted.
TEST(Variants, DriverLinksACoveringSubset) {
    glContext();
    const auto start = std::chrono::steady_clock::now();
    int linked = 0;
    for (int t = 0; t < kTechniqueCount; ++t) {
        const std::vector<ShaderVariant> subset = coveringSubset(TechniqueKind(t));
        // Every pair really is covered (the greedy loop's claim, checked independently).
        std::set<ValuePair> need, have;
        for (const auto& v : allVariants(TechniqueKind(t)))
            for (const auto& p : pairsOf(v)) need.insert(p);
        for (const auto& v : subset)
            for (const auto& p : pairsOf(v)) have.insert(p);
        EXPECT_EQ(need, have);
        for (const ShaderVariant& v : subset) {
            const ProgramBuild build = ProgramBuild::build(expandShader(shaderRoot(), "parallax.vert", v.defines()),
                                                           expandShader(shaderRoot(), "parallax.frag", v.defines()));
            EXPECT_TRUE(build.program.valid()) << techniqueName(v.technique) << " key " << v.key() << ":\n"
                                               << build.log();
            ++linked;
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[driver] %d variants compiled and linked (pairwise covering of %zu) in %.1f s\n", linked,
                allVariants().size(), seconds);
}

std::vector<std::string> activeUniforms(GLuint program) {
    GLint count = 0;
    glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &count);
    std::vector<std::string> names;
    for (GLint i = 0; i < count; ++i) {
        char name[256];
        GLsizei length = 0;
        glGetActiveUniformName(program, GLuint(i), sizeof name, &length, name);
        names.emplace_back(name, size_t(length));
    }
    return names;
}

Preset effectPreset(TechniqueKind technique, std::vector<std::string> effects) {
    Preset p = makePreset(technique, "bricks", MeshKind::Plane, 35.0f, 0.08f, 1.0f, {96, 96});
    p.effects = std::move(effects);
    p.light = Light{};
    p.light->direction = {-0.6f, 0.2f, 0.35f};  // low: long shadows
    return p;
}

RenderTargets renderPreset(const Preset& p) {
    Renderer& r = glRenderer();
    const HeightMap map = generateHeightMap(p.heightMap.generator);
    r.setScene(p, map, deriveAlbedo(map));
    r.render();
    return r.readback(true);
}

bool sameBits(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size()) return false;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const float x = a.pixels[i], y = b.pixels[i];
        if (!(x == y) && !(std::isnan(x) && std::isnan(y))) return false;
    }
    return true;
}

bool hasUniform(const std::vector<std::string>& names, const std::string& prefix) {
    return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
}

TEST(Variants, NoLightMeansNoLightOrShadowUniforms) {
    Preset p = effectPreset(TechniqueKind::Pom, {"lighting", "self_shadow"});
    renderPreset(p);
    const auto lit = activeUniforms(glRenderer().programId());
    for (const char* u : {"uLightDirection", "uLightColor", "uAmbient", "uHeightGradient", "uShadowSteps"})
        EXPECT_TRUE(hasUniform(lit, u)) << u << " not active with a light (the check could not fail)";
    p.light.reset();
    renderPreset(p);
    EXPECT_FALSE(glRenderer().variant().has(Effect::Lighting));
    EXPECT_FALSE(glRenderer().variant().has(Effect::SelfShadow));
    const auto unlit = activeUniforms(glRenderer().programId());
    ASSERT_FALSE(unlit.empty());
    for (const char* u : {"uLight", "uAmbient", "uHeightGradient", "uShadow"})
        EXPECT_FALSE(hasUniform(unlit, u)) << u << "* is active in the no-light program";
    EXPECT_TRUE(hasUniform(unlit, "uParams.heightScale"));
}

// Each rule of filterEffects: the filter says it dropped the effect, and the dropped variant's
// picture (colour and the technique's uv) is exactly what the variant with the effect forced back
// in draws (Renderer::setEffectOverride past the filter), so the effect could not have shown.
// Two rules are definitions rather than optimisations and are compared the other way (the
// picture with the effect listed equals the one without it): lighting without a light ("light":
// null means unlit; the lighting code forced in would light the scene with a light nobody gave),
// and silhouette clipping under repeat (a repeating map has no edge: forced in, the clip cuts the
// surface wherever uv leaves [0, 1], which is everywhere but the first tile).
TEST(Variants, DroppedEffectCouldNotHaveShown) {
    struct Case {
        const char* name;
        std::function<void(Preset&)> scene;
        std::string effect;
        bool definitional = false;
    };
    const Case cases[] = {
        {"shadow_without_light", [](Preset& p) { p.light.reset(); }, "self_shadow"},
        {"lighting_without_light", [](Preset& p) { p.light.reset(); }, "lighting", true},
        {"clip_under_repeat", [](Preset& p) { p.wrap = Wrap::Repeat; }, "silhouette_clip", true},
        {"depth_on_flat", [](Preset& p) { p.technique.kind = TechniqueKind::Flat; }, "depth_offset"},
        {"lod_on_flat", [](Preset& p) { p.technique.kind = TechniqueKind::Flat; }, "lod_fade"},
        {"shadow_at_zero_scale", [](Preset& p) { p.technique.heightScale = 0.0f; }, "self_shadow"},
        {"lighting_under_debug_view", [](Preset& p) { p.effects = {"debug_uv"}; }, "lighting"},
    };
    Renderer& r = glRenderer();
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        Preset without = effectPreset(TechniqueKind::Pom, {"lighting"});
        c.scene(without);
        without.effects.erase(std::remove(without.effects.begin(), without.effects.end(), c.effect),
                              without.effects.end());
        Preset with = without;
        with.effects.push_back(c.effect);
        const RenderTargets dropped = renderPreset(with);
        const EffectSelection filtered = r.effects();
        EXPECT_TRUE(std::any_of(filtered.dropped.begin(), filtered.dropped.end(),
                                [&](const DroppedEffect& d) { return d.name == c.effect; }));
        const std::optional<Effect> effect = effectFromName(c.effect);
        ASSERT_TRUE(effect);
        ASSERT_FALSE(filtered.has(*effect));
        RenderTargets other;
        if (c.definitional) {
            other = renderPreset(without);
        } else {
            EffectSelection forced = filtered;
            forced.kept |= effectBit(*effect);
            r.setEffectOverride(forced);
            other = renderPreset(with);
            r.setEffectOverride(std::nullopt);
            EXPECT_NE(variantFor(with.technique.kind, forced).key(), variantFor(with.technique.kind, filtered).key())
                << "forcing the effect in did not change the variant";
        }
        EXPECT_TRUE(sameBits(dropped.color, other.color)) << "colour differs";
        EXPECT_TRUE(sameBits(dropped.uvTo, other.uvTo)) << "uv differs";
    }
    // Control: the same comparison sees a kept effect (so the cases above could fail).
    const RenderTargets plain = renderPreset(effectPreset(TechniqueKind::Pom, {"lighting"}));
    const RenderTargets shadowed = renderPreset(effectPreset(TechniqueKind::Pom, {"lighting", "self_shadow"}));
    EXPECT_FALSE(sameBits(plain.color, shadowed.color));
    // Self-shadow on `flat` was dropped until this test forced it in and saw it show (it shades from
    // the relief's height at To): now kept, and it does change the picture.
    const RenderTargets flatPlain = renderPreset(effectPreset(TechniqueKind::Flat, {"lighting"}));
    const RenderTargets flatShadowed = renderPreset(effectPreset(TechniqueKind::Flat, {"lighting", "self_shadow"}));
    EXPECT_TRUE(glRenderer().effects().has(Effect::SelfShadow));
    EXPECT_FALSE(sameBits(flatPlain.color, flatShadowed.color));
}

int coveredPixels(const RenderTargets& t) { return int(t.coveredPixels()); }

TEST(Variants, EffectsKeepTheTechniquesUv) {
    const RenderTargets base = renderPreset(effectPreset(TechniqueKind::Relief, {}));
    ASSERT_GT(coveredPixels(base), 1000);
    for (const std::vector<std::string>& effects :
         {std::vector<std::string>{"lighting"}, {"lighting", "self_shadow"}, {"depth_offset"}, {"debug_steps"},
          {"debug_uv"}, {"debug_eye"}}) {
        SCOPED_TRACE(effects.back());
        const RenderTargets t = renderPreset(effectPreset(TechniqueKind::Relief, effects));
        EXPECT_TRUE(sameBits(base.uvTo, t.uvTo));
        EXPECT_TRUE(sameBits(base.eyeSteps, t.eyeSteps));
    }
}

TEST(Variants, SelfShadowOnlyDarkens) {
    const RenderTargets lit = renderPreset(effectPreset(TechniqueKind::Pom, {"lighting"}));
    const RenderTargets shadowed = renderPreset(effectPreset(TechniqueKind::Pom, {"lighting", "self_shadow"}));
    int darker = 0;
    for (size_t i = 0; i < lit.color.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        EXPECT_LE(shadowed.color.pixels[i], lit.color.pixels[i] + 1e-6f) << "pixel channel " << i;
        darker += shadowed.color.pixels[i] < lit.color.pixels[i] - 0.05f;
    }
    EXPECT_GT(darker, 100) << "the low light casts visible shadows";
}

TEST(Variants, DepthOffsetKeepsItsConservativeLayout) {
    for (float r : {1.0f, 0.0f, 0.5f}) {
        SCOPED_TRACE(r);
        Preset p = effectPreset(TechniqueKind::Pom, {});
        p.technique.referencePlane = r;
        const RenderTargets base = renderPreset(p);
        p.effects = {"depth_offset"};
        const RenderTargets offset = renderPreset(p);
        EXPECT_EQ(glRenderer().variant().depthLayout, depthLayoutFor(r));
        int greater = 0, less = 0;
        for (size_t i = 0; i < base.depth.pixels.size(); ++i) {
            if (!base.covered(i)) continue;
            greater += offset.depth.pixels[i] > base.depth.pixels[i];
            less += offset.depth.pixels[i] < base.depth.pixels[i];
        }
        if (r == 1.0f) {
            EXPECT_EQ(less, 0);
        }
        if (r == 0.0f) {
            EXPECT_EQ(greater, 0);
        }
        EXPECT_GT(r == 0.0f ? less : greater, 100);
        if (r == 0.5f) {
            EXPECT_GT(less, 100);
        }
    }
}

TEST(Variants, SilhouetteClipDiscardsWhereUvLeavesTheMap) {
    Preset p = effectPreset(TechniqueKind::Relief, {"lighting"});
    p.wrap = Wrap::Clamp;
    p.camera.elevationDeg = 20.0f;
    p.technique.heightScale = 0.15f;
    const RenderTargets base = renderPreset(p);
    int outside = 0;
    for (size_t i = 0; i < base.uvTo.pixels.size(); i += 4) {
        const float u = base.uvTo.pixels[i], v = base.uvTo.pixels[i + 1];
        outside += base.covered(i / 4) && (u < 0.0f || v < 0.0f || u > 1.0f || v > 1.0f);
    }
    ASSERT_GT(outside, 20) << "the scene must have uv leaving the map";
    p.effects.push_back("silhouette_clip");
    const RenderTargets clipped = renderPreset(p);
    EXPECT_TRUE(glRenderer().variant().has(Effect::SilhouetteClip));
    EXPECT_EQ(coveredPixels(clipped), coveredPixels(base) - outside);
    for (size_t i = 0; i < clipped.uvTo.pixels.size(); i += 4) {
        const float u = clipped.uvTo.pixels[i], v = clipped.uvTo.pixels[i + 1];
        if (!clipped.covered(i / 4)) continue;
        EXPECT_TRUE(u >= 0.0f && v >= 0.0f && u <= 1.0f && v <= 1.0f);
        EXPECT_EQ(u, base.uvTo.pixels[i]);  // kept fragments: the technique's uv unchanged
    }
}

TEST(Variants, LodFadeFadesToFlatWhereTheMapIsMinified) {
    // A 256-texel map repeated 8 times on the plane at 96 px: far past mip 1.5 everywhere.
    Preset p = effectPreset(TechniqueKind::Pom, {"lighting"});
    p.heightMap.generator.width = p.heightMap.generator.height = 256;
    p.mesh.uvScale = {8.0f, 8.0f};
    const RenderTargets base = renderPreset(p);
    p.effects.push_back("lod_fade");
    const RenderTargets faded = renderPreset(p);
    int flatPixels = 0, covered = 0, marchedBase = 0;
    for (size_t i = 0; i < faded.uvTo.pixels.size(); i += 4) {
        if (!faded.covered(i / 4)) continue;
        ++covered;
        marchedBase += base.eyeSteps.pixels[i + 3] > 0.0f;
        const bool atTo = faded.uvTo.pixels[i] == faded.uvTo.pixels[i + 2] &&
                          faded.uvTo.pixels[i + 1] == faded.uvTo.pixels[i + 3];
        if (atTo && faded.eyeSteps.pixels[i + 3] == 0.0f) ++flatPixels;
    }
    EXPECT_GT(marchedBase, covered / 2);
    EXPECT_GT(flatPixels, covered / 2) << "most of the minified plane is faded fully to flat (no march)";
}

}  // namespace
}  // namespace plab::test
