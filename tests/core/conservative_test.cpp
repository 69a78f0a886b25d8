// The conservative techniques (core/technique_table.h: maxmip, distance) never answer a point past
// the first hit B, on the CPU twin: for each map of tests/conservative_cases.h, each conservative
// technique at its default and larger settings (and distance with sphere tracing only), random
// fragments at elevations from 60 down to 3 degrees, the signed error against B (along the ray's
// direction of travel, > 0 = past B) stays within kConservativeTolTexels. The GPU's twin of this
// test, with a shipped texture set besides, is tests/gl/conservative_gpu_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "conservative_cases.h"
#include "core/exact_hit.h"
#include "core/probe.h"
#include "hash_rng.h"

namespace plab::test {
namespace {

struct Case {
    ConservativeMap map;
    float referencePlane;
};

void PrintTo(const Case& c, std::ostream* os) {
    *os << c.map.name << " r=" << c.referencePlane;
}

class Conservative : public testing::TestWithParam<Case> {};

TEST_P(Conservative, NoAnswerPassesTheFirstHit) {
    const Case& c = GetParam();
    const HeightMap map = generateHeightMap(c.map.spec);
    const auto [lo, hi] = std::minmax_element(map.texels().begin(), map.texels().end());
    ASSERT_GT(*hi - *lo, 0.5f) << "a flat map tests nothing";
    const Wrap wrap = Wrap::Repeat;
    const ExactHitSolver exact(map, wrap);
    constexpr float kScale = 0.06f;
    std::vector<ConservativeSetting> settings = conservativeSettings(kScale, c.referencePlane);
    ConservativeSetting sphereOnly{"distance_sphere_only", {}};
    sphereOnly.settings.kind = TechniqueKind::Distance;
    sphereOnly.settings.heightScale = kScale;
    sphereOnly.settings.referencePlane = c.referencePlane;
    sphereOnly.settings.refineSteps = 0;
    settings.push_back(sphereOnly);
    ASSERT_GE(settings.size(), 5u) << "distance and maxmip, default and larger, are conservative";
    for (const ConservativeSetting& setting : settings) {
        const TechniqueResources resources = techniqueResources(setting.settings, map, wrap);
        int rays = 0, travelled = 0, grazes = 0;
        double worst = -1e300;
        HashRng rng{0x5eed + uint64_t(c.referencePlane * 10)};
        for (double elevation : {60.0, 40.0, 20.0, 10.0, 5.0, 3.0})
            for (int k = 0; k < 150; ++k) {
                const double az = 2.0 * M_PI * rng.next(), el = elevation * M_PI / 180.0;
                const glm::dvec3 E(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
                // Rays that start on the plateau of a map at r = 1 hit at To itself: draw To again
                // (at most 100 times) until the ray starts over lower relief.
                glm::vec2 To(float(rng.next()), float(rng.next()));
                for (int tries = 0; tries < 100 && map.sample(To.x, To.y, wrap) > 0.999; ++tries)
                    To = glm::vec2(float(rng.next()), float(rng.next()));
                const ExactHit b = exact.intersect(glm::dvec2(To), E, kScale, c.referencePlane);
                ASSERT_TRUE(b.found());
                const TechniqueResult got =
                    runTechnique(setting.settings, map, wrap, To, glm::vec3(E), resources,
                                 conservativeFootprint(map.width(), map.height()));
                double e = signedErrorTexels(glm::dvec2(got.uv), b.uv, E, map.width(), map.height());
                // A graze (kGrazeDepth) counts as at B.
                if (e > kConservativeTolTexels &&
                    deepestBetween(map, wrap, glm::dvec2(To), E, kScale, c.referencePlane, b.z,
                                   rayHeightAt(glm::dvec2(To), E, glm::dvec2(got.uv))) <=
                        kGrazeDepth * kScale) {
                    ++grazes;
                    e = 0.0;
                }
                ++rays;
                // Rays whose B is a texel or more from To: the ones that can pass an occluder.
                if (errorTexels(glm::dvec2(To), b.uv, map.width(), map.height()) >= 1.0) ++travelled;
                worst = std::max(worst, e);
                EXPECT_LE(e, kConservativeTolTexels)
                    << setting.name << " at To (" << To.x << ", " << To.y << "), elevation " << elevation
                    << ", azimuth " << az * 180.0 / M_PI << ": " << e << " texels past B after " << got.steps
                    << " steps";
            }
        std::printf(
            "[conservative] %-11s r=%.1f %-22s rays %d (travelling %d)  max signed error %+.2e texels "
            "(grazes %d)\n",
            c.map.name, c.referencePlane, setting.name.c_str(), rays, travelled, worst, grazes);
        EXPECT_GE(travelled, rays / 10) << "too few rays travel for the check to mean anything";
    }
}

std::vector<Case> cases() {
    std::vector<Case> out;
    for (const ConservativeMap& m : conservativeMaps())
        for (float r : {1.0f, 0.5f}) out.push_back({m, r});
    return out;
}

INSTANTIATE_TEST_SUITE_P(Maps, Conservative, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<Case>& p) {
                             return std::string(p.param.map.name) +
                                    (p.param.referencePlane == 1.0f ? "_r1" : "_r05");
                         });

}  // namespace
}  // namespace plab::test
