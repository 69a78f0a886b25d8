// The stability grid (issue 5): every technique over hard inputs (grazing, zero and back-facing
// views; zero, unnormalised and non-finite eye vectors; zero, tiny and huge height scales; every
// reference plane; step counts 0, 1 and far past the cap; flat, spiky, discontinuous and 1x1 maps;
// repeat and clamp at the borders; uv offset by 0, 1024 and 65536 tiles). The full product is
// too large, so the cases are an all-pairs covering design over those factors (every pair of
// levels of every two factors appears in at least one case), each run for every technique.
// What must hold is one table, kBounds below. No NaN-replacing guard exists anywhere to hide a
// NaN made inside: the shared technique source has none, and the twin runs it as is.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numeric>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/exact_hit.h"
#include "core/generators.h"
#include "core/limits.h"
#include "core/probe.h"
#include "core/technique.h"
#include "stability_grid.h"

namespace plab {
namespace {
using namespace plab::grid;

// [SECTION] the grid --------------------------------------------------------------------------------
struct Tally {
    int cases = 0;
    std::map<std::string, int> failures;  // by kind: non-finite, step cap, unusable eye, bound, off ray
};

TEST(StabilityGrid, EveryTechniqueHoldsItsBoundsOverTheAllPairsGrid) {
    const std::vector<Row> rows = allPairs();
    std::map<int, Tally> tallies;
    for (const Row& row : rows)
        for (const TechniqueBound& tb : kBounds) {
            const Case c = makeCase(row, tb.kind);
            const TechniqueResources res = techniqueResources(c.settings, *c.map, c.wrap);
            const TechniqueResult r = runTechnique(c.settings, *c.map, c.wrap, c.To, c.eye, res);
            Tally& t = tallies[int(tb.kind)];
            ++t.cases;
            std::string detail;
            if (const auto failure = checkResult(c, tb, r.uv, r.steps, &detail)) {
                ++t.failures[*failure];
                ADD_FAILURE() << *failure << " (" << detail << ", " << r.steps << " steps): " << describe(c);
            }
        }
    std::printf("[stability] %zu all-pairs cases x %d techniques (CPU)\n", rows.size(), kTechniqueCount);
    for (const auto& [k, t] : tallies) {
        std::string f;
        for (const auto& [kind, n] : t.failures) f += " " + kind + ": " + std::to_string(n);
        std::printf("[stability] %-15s cases %4d  failures%s\n", techniqueName(TechniqueKind(k)), t.cases,
                    f.empty() ? " none" : f.c_str());
    }
}

TEST(StabilityGrid, CoversEveryPairOfLevels) {
    const std::vector<Row> rows = allPairs();
    for (int a = 0; a < kFactorCount; ++a)
        for (int b = a + 1; b < kFactorCount; ++b)
            for (int i = 0; i < kFactors[a].levels; ++i)
                for (int j = 0; j < kFactors[b].levels; ++j)
                    EXPECT_TRUE(std::any_of(rows.begin(), rows.end(),
                                            [&](const Row& r) { return r[size_t(a)] == i && r[size_t(b)] == j; }))
                        << kFactors[a].name << "=" << i << " with " << kFactors[b].name << "=" << j;
    // Far fewer than the full product (11*7*4*7*3*4*7*2*3*3 = 4.3 million).
    EXPECT_LT(rows.size(), 200u);
}

// Statistically over rays: with the mean error against the exact hit (texels) over 400 random
// fragments at 20 and 5 degrees, doubling the steps never makes a marching technique worse by more
// than 2% (sampling noise of a layer boundary moving across a feature), and 256 steps bring it
// below kMinErrorFall of the 4-step error (measured: 0.031 for relief at 5 degrees, the weakest).
constexpr double kMinErrorFall = 0.25;
TEST(StabilityGrid, MeanErrorFallsWithSteps) {
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 64;
    const HeightMap map = generateHeightMap(spec);
    const ExactHitSolver solver(map, Wrap::Repeat);
    for (const TechniqueBound& tb : kBounds) {
        if (!tb.errorShrinksWithSteps) continue;
        for (double elDeg : {20.0, 5.0}) {
            double previous = INFINITY, first = NAN;
            for (int n : {4, 8, 16, 32, 64, 128, 256}) {
                TechniqueSettings s;
                s.kind = tb.kind;
                s.heightScale = 0.05f;
                s.minSteps = s.maxSteps = s.coneSteps = s.distanceSteps = n;
                s.refineSteps = 4;
                double sum = 0.0;
                int count = 0;
                uint32_t state = 12345u;
                auto rnd = [&state] {
                    state = state * 1664525u + 1013904223u;
                    return double(state >> 8) / double(1u << 24);
                };
                for (int k = 0; k < 400; ++k) {
                    const double el = elDeg * M_PI / 180.0, az = rnd() * 2.0 * M_PI;
                    const glm::vec3 E(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)),
                                      float(std::sin(el)));
                    const glm::vec2 To{float(rnd()), float(rnd())};
                    const ExactHit hit = solver.intersect(glm::dvec2(To), glm::dvec3(E), s.heightScale, s.referencePlane);
                    if (!hit.found()) continue;
                    const TechniqueResult r = runTechnique(s, map, Wrap::Repeat, To, E);
                    sum += errorTexels(glm::dvec2(r.uv), hit.uv, map.width(), map.height());
                    ++count;
                }
                const double mean = sum / count;
                EXPECT_LE(mean, previous * 1.02 + 1e-6)
                    << techniqueName(tb.kind) << " at " << elDeg << " deg: " << n << " steps";
                previous = mean;
                if (std::isnan(first)) first = mean;
            }
            // Not merely "does not grow": more steps must buy accuracy (a technique that ignores
            // its step count, or returns To, fails here).
            EXPECT_LT(previous, kMinErrorFall * first) << techniqueName(tb.kind) << " at " << elDeg << " deg";
            std::printf("[stability] %-7s %4.0f deg: mean error at 4 steps %.4f, at 256 steps %.4f texels\n",
                        techniqueName(tb.kind), elDeg, first, previous);
        }
    }
}

// maxmip equals the exact hit wherever its cap is not reached, over the grid's usable cases.
TEST(StabilityGrid, MaxmipEqualsTheExactHitWhereItsCapIsNotReached) {
    int compared = 0, capped = 0;
    for (const Row& row : allPairs()) {
        Case c = makeCase(row, TechniqueKind::Maxmip);
        c.settings.maxmipSteps = TechniqueSettings{}.maxmipSteps;  // the default cap, not the row's
        const TechniqueSettings s = c.settings.sanitized();
        const glm::vec3 E = unitEye(c.eye);
        if (E.z < kMinEz || !(s.heightScale > 0.0f)) continue;
        const ExactHitSolver solver(*c.map, c.wrap);
        const ExactHit hit = solver.intersect(glm::dvec2(c.To), glm::dvec3(E), s.heightScale, s.referencePlane);
        if (!hit.found()) continue;
        const TechniqueResult r = runTechnique(c.settings, *c.map, c.wrap, c.To, E, techniqueResources(c.settings, *c.map, c.wrap));
        if (r.capReached) {
            ++capped;
            continue;
        }
        const double e = errorTexels(glm::dvec2(r.uv), hit.uv, c.map->width(), c.map->height());
        // float arithmetic on |uv| up to 65536: a few ulps of uv, in texels.
        const double tol = 1e-3 + roundingAllowance(c.To, 0.0) * std::max(c.map->width(), c.map->height());
        EXPECT_LE(e, tol) << describe(c);
        ++compared;
    }
    std::printf("[stability] maxmip vs exact: %d compared, %d reached the cap\n", compared, capped);
    EXPECT_GT(compared, 20);
}

}  // namespace
}  // namespace plab

namespace plab {
namespace {

// Huge uv: the same fragment moved by 2^k tiles, k = 0..24. The bounds must hold at every offset
// (with the rounding allowance of float uv there); the error against the exact hit (which keeps
// its precision at any offset) shows where float uv stops resolving texels. Printed for the notes.
TEST(StabilityGrid, UvOffsetSweepKeepsBoundsAndReportsPrecision) {
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 64;
    const HeightMap map = generateHeightMap(spec);
    const ExactHitSolver solver(map, Wrap::Repeat);
    const glm::vec3 E = unitEye({0.6f, 0.3f, 0.35f});
    std::printf("[uv-offset] error in texels against the exact hit, 64^2 noise map, s = 0.05, E = (%.2f, %.2f, %.2f)\n",
                E.x, E.y, E.z);
    std::printf("[uv-offset] %-10s", "tiles");
    for (const TechniqueBound& tb : kBounds) std::printf(" %14s", techniqueName(tb.kind));
    std::printf("\n");
    for (int k = 0; k <= 24; k += 2) {
        const float offset = float(1 << k);
        const glm::vec2 To = glm::vec2(0.37f, 0.61f) + glm::vec2(offset);
        const ExactHit hit = solver.intersect(glm::dvec2(To), glm::dvec3(E), 0.05, 1.0);
        ASSERT_TRUE(hit.found());
        std::printf("[uv-offset] 2^%-8d", k);
        for (const TechniqueBound& tb : kBounds) {
            TechniqueSettings s;
            s.kind = tb.kind;
            s.heightScale = 0.05f;
            const TechniqueResult r = runTechnique(s, map, Wrap::Repeat, To, E, techniqueResources(s, map, Wrap::Repeat));
            ASSERT_TRUE(std::isfinite(r.uv.x) && std::isfinite(r.uv.y)) << techniqueName(tb.kind) << " at 2^" << k;
            const double exy = std::hypot(double(E.x), double(E.y));
            const double bound = tb.bound == Bound::Identity         ? 0.0
                                 : tb.bound == Bound::ParallaxOffset ? 0.05 * exy / std::max(double(E.z), 1e-3)
                                 : tb.bound == Bound::LimitedOffset  ? 0.05 * exy
                                                                     : 0.05 * exy / E.z;
            const double off = glm::length(glm::dvec2(r.uv) - glm::dvec2(To));
            EXPECT_LE(off, bound + (tb.bound == Bound::Identity ? 0.0 : roundingAllowance(To, bound)))
                << techniqueName(tb.kind) << " at 2^" << k << " tiles";
            std::printf(" %14.4g", errorTexels(glm::dvec2(r.uv), hit.uv, map.width(), map.height()));
        }
        std::printf("\n");
    }
}

}  // namespace
}  // namespace plab
