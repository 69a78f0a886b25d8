// The Figure-7 cross-section's data against probeFragment's output: every technique's samples and
// answer, B, the ray and the height profile, for a table of maps, views and reference planes.
#include <cmath>
#include <string>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/cross_section.h"
#include "core/generators.h"

namespace plab {
namespace {

struct Case {
    const char* name;
    const char* generator;
    glm::vec2 To;
    glm::vec3 eye;
    float heightScale, referencePlane;
};

const Case kCases[] = {
    {"noise_grazing_r1", "noise", {0.31f, 0.62f}, {0.9f, 0.3f, 0.14f}, 0.06f, 1.0f},
    {"bumps_steep_r1", "bumps", {0.5f, 0.25f}, {-0.2f, 0.3f, 0.93f}, 0.05f, 1.0f},
    {"pillars_45_r0", "pillars", {0.12f, 0.77f}, {0.5f, -0.5f, 0.7f}, 0.08f, 0.0f},
    {"sine_mid_r05", "sine", {0.9f, 0.1f}, {-0.6f, -0.1f, 0.4f}, 0.04f, 0.5f},
};

std::vector<TechniqueKind> allKinds() {
    std::vector<TechniqueKind> kinds;
    for (int k = 0; k < kTechniqueCount; ++k) kinds.push_back(TechniqueKind(k));
    return kinds;
}

class CrossSectionCases : public ::testing::TestWithParam<Case> {};

TEST_P(CrossSectionCases, MatchesTheProbe) {
    const Case& c = GetParam();
    GeneratorSpec spec;
    spec.name = c.generator;
    spec.width = spec.height = 128;
    const HeightMap map = generateHeightMap(spec);
    const ExactHitSolver solver(map, Wrap::Repeat);
    TechniqueSettings settings;
    settings.heightScale = c.heightScale;
    settings.referencePlane = c.referencePlane;
    const ProbeResult probe = probeFragment(settings, solver, c.To, c.eye, allKinds());
    ASSERT_TRUE(probe.exact.found());
    const CrossSection x = buildCrossSection(probe, settings, map, Wrap::Repeat, 300, 2.0);
    ASSERT_TRUE(x.valid);
    ASSERT_FALSE(x.vertical);
    const double s = c.heightScale, r = c.referencePlane;
    const glm::dvec3 E(probe.eyeTS);
    const int W = map.width(), H = map.height();
    // The ray: t(z) = -z |E.xy in texels| / E.z, entering at s(1 - r) and leaving at -s r.
    EXPECT_NEAR(x.tPerZ, std::hypot(E.x * W, E.y * H) / E.z, 1e-9);
    EXPECT_NEAR(x.rayEntry.z, s * (1 - r), 1e-7);
    EXPECT_NEAR(x.rayExit.z, -s * r, 1e-7);
    EXPECT_NEAR(x.rayEntry.t, -x.tPerZ * x.rayEntry.z, 1e-9);
    // B: on the ray and on the relief.
    ASSERT_TRUE(x.exact);
    EXPECT_NEAR(x.exact->z, probe.exact.z, 1e-12);
    EXPECT_NEAR(x.exact->t, -x.tPerZ * probe.exact.z, 1e-6);
    EXPECT_NEAR(s * (map.sample(probe.exact.uv.x, probe.exact.uv.y, Wrap::Repeat) - r), x.exact->z, 1e-6);
    // Each answer: t - t_B is the probe's signed error; samples are the probe's, in order.
    ASSERT_EQ(x.answers.size(), probe.techniques.size());
    for (size_t k = 0; k < x.answers.size(); ++k) {
        const SectionAnswer& a = x.answers[k];
        const ProbedTechnique& p = probe.techniques[k];
        SCOPED_TRACE(techniqueName(p.kind));
        EXPECT_EQ(a.kind, p.kind);
        ASSERT_TRUE(p.signedErrorTexels && a.signedErrorTexels);
        EXPECT_NEAR(a.onRay.t - x.exact->t, *p.signedErrorTexels, 1e-6);
        EXPECT_DOUBLE_EQ(*a.errorTexels, *p.errorTexels);
        ASSERT_EQ(a.samples.size(), p.result.samples.size());
        for (size_t i = 0; i < a.samples.size(); ++i) {
            const glm::dvec3 q(p.result.samples[i]);
            const glm::dvec2 dTex((q.x - c.To.x) * W, (q.y - c.To.y) * H);
            EXPECT_NEAR(a.samples[i].t, glm::dot(dTex, glm::normalize(glm::dvec2(-E.x * W, -E.y * H))), 1e-6);
            EXPECT_DOUBLE_EQ(a.samples[i].z, q.z);
        }
        if (p.kind != TechniqueKind::Flat && p.kind != TechniqueKind::Parallax &&
            p.kind != TechniqueKind::OffsetLimited) {
            EXPECT_GE(a.samples.size(), 2u) << "a marching technique records its fetches";
        }
        // Every answer here moves along E.xy, so it lies on the ray's line (float uv: ~1e-4 texel).
        EXPECT_LT(a.offRayTexels, 2e-3);
        EXPECT_NEAR(a.onRelief.z, s * (map.sample(a.uv.x, a.uv.y, Wrap::Repeat) - r), 1e-9);
        EXPECT_GE(a.onRay.t, x.profile.front().t);
        EXPECT_LE(a.onRay.t, x.profile.back().t);
    }
    // Plain parallax (Kaneko): Tn is the ray at z = s (h(To) - r).
    const SectionAnswer& tn = x.answers[size_t(TechniqueKind::Parallax)];
    EXPECT_NEAR(tn.onRay.z, s * (sampleBilinearF(map, Wrap::Repeat, c.To) - r), 1e-5);
    // Flat stays at To.
    EXPECT_NEAR(x.answers[size_t(TechniqueKind::Flat)].onRay.t, 0.0, 1e-9);
    // The profile: ascending, 300 samples of s (h - r) along the travel direction, margins included.
    ASSERT_EQ(x.profile.size(), 300u);
    EXPECT_LE(x.profile.front().t, std::min(x.rayEntry.t, x.rayExit.t) - 2.0 + 1e-9);
    EXPECT_GE(x.profile.back().t, std::max(x.rayEntry.t, x.rayExit.t) + 2.0 - 1e-9);
    for (size_t i = 0; i < x.profile.size(); ++i) {
        if (i > 0) {
            EXPECT_GT(x.profile[i].t, x.profile[i - 1].t);
        }
        const glm::dvec2 uv = glm::dvec2(c.To) + x.profile[i].t * x.travelUv;
        EXPECT_NEAR(x.profile[i].z, s * (map.sample(uv.x, uv.y, Wrap::Repeat) - r), 1e-12);
    }
    // The profile meets the ray at B: the ray is above the relief just before B, on it at B.
    const double zReliefAtB = s * (map.sample(probe.exact.uv.x, probe.exact.uv.y, Wrap::Repeat) - r);
    EXPECT_NEAR(zReliefAtB, -x.exact->t / x.tPerZ, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Table, CrossSectionCases, ::testing::ValuesIn(kCases),
                         [](const auto& param) { return std::string(param.param.name); });

// A constant map: B is where the ray reaches s (h - r); parallax is exact there (error 0).
TEST(CrossSection, ConstantMapPutsBWhereTheRayMeetsThePlateau) {
    const HeightMap map(4, 4, std::vector<float>(16, 0.25f));
    const ExactHitSolver solver(map, Wrap::Repeat);
    TechniqueSettings settings;
    settings.heightScale = 0.1f;
    settings.referencePlane = 1.0f;
    const ProbeResult probe = probeFragment(settings, solver, {0.5f, 0.5f}, {0.6f, 0.0f, 0.8f},
                                            {TechniqueKind::Parallax, TechniqueKind::Pom});
    const CrossSection x = buildCrossSection(probe, settings, map, Wrap::Repeat, 50, 1.0);
    ASSERT_TRUE(x.exact);
    const double zB = 0.1 * (0.25 - 1.0);
    EXPECT_NEAR(x.exact->z, zB, 1e-7);  // s is a float (0.1f)
    EXPECT_NEAR(x.exact->t, -zB * 4 * 0.6 / 0.8, 1e-6);  // W = 4 texels per uv
    EXPECT_NEAR(*x.answers[0].signedErrorTexels, 0.0, 1e-4);
    for (const SectionPoint& p : x.profile) EXPECT_NEAR(p.z, zB, 1e-7);
    EXPECT_DOUBLE_EQ(x.travelUv.x, -0.25);  // one texel against E.x
    EXPECT_DOUBLE_EQ(x.travelUv.y, 0.0);
}

TEST(CrossSection, VerticalAndBackFacingViews) {
    const HeightMap map(4, 4, std::vector<float>(16, 0.5f));
    const ExactHitSolver solver(map, Wrap::Repeat);
    const TechniqueSettings settings;
    const ProbeResult down = probeFragment(settings, solver, {0.3f, 0.3f}, {0, 0, 1}, {TechniqueKind::Pom});
    const CrossSection v = buildCrossSection(down, settings, map, Wrap::Repeat);
    EXPECT_TRUE(v.valid);
    EXPECT_TRUE(v.vertical);
    ASSERT_TRUE(v.exact);
    EXPECT_DOUBLE_EQ(v.exact->t, 0.0);
    EXPECT_DOUBLE_EQ(v.answers[0].onRay.t, 0.0);
    const ProbeResult back = probeFragment(settings, solver, {0.3f, 0.3f}, {0.2f, 0, -1}, {TechniqueKind::Pom});
    const CrossSection b = buildCrossSection(back, settings, map, Wrap::Repeat);
    EXPECT_FALSE(b.valid);
    EXPECT_TRUE(b.answers.empty());
    EXPECT_FALSE(b.exact);
}

}  // namespace
}  // namespace plab
