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

namespace plab {
namespace {

// [SECTION] what must hold, per technique ---------------------------------------------------------
enum class Bound {
    Identity,        // flat: uv == To
    ParallaxOffset,  // |uv - To| <= s |E.xy| / max(E.z, PLAB_PARALLAX_MIN_EZ)
    LimitedOffset,   // |uv - To| <= s |E.xy|
    OnRayInSlab,     // uv = To + z E.xy/E.z with z in [-s r, s (1 - r)]
};

struct TechniqueBound {
    TechniqueKind kind;
    Bound bound;
    bool errorShrinksWithSteps;  // statistically: mean error over random rays does not grow with steps
    bool exactWhereCapNotReached;
};

const TechniqueBound kBounds[] = {
    {TechniqueKind::Flat, Bound::Identity, false, false},
    {TechniqueKind::Parallax, Bound::ParallaxOffset, false, false},
    {TechniqueKind::OffsetLimited, Bound::LimitedOffset, false, false},
    {TechniqueKind::Steep, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Pom, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Relief, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Secant, Bound::OnRayInSlab, true, false},
    {TechniqueKind::Cone, Bound::OnRayInSlab, false, false},
    {TechniqueKind::Distance, Bound::OnRayInSlab, false, false},
    {TechniqueKind::Maxmip, Bound::OnRayInSlab, false, true},
};
static_assert(std::size(kBounds) == size_t(kTechniqueCount), "every technique needs its row");

constexpr float kParallaxMinEz = 1e-3f;  // PLAB_PARALLAX_MIN_EZ (shaders/techniques/common.glsl)
constexpr float kMinEz = 1e-7f;          // PLAB_MIN_EZ

// [SECTION] the factors and an all-pairs covering design -----------------------------------------
struct Factor {
    const char* name;
    int levels;
};
const Factor kFactors[] = {
    {"elevation", 11}, {"eye_form", 7}, {"azimuth", 4}, {"height_scale", 7}, {"reference_plane", 3},
    {"steps", 4},      {"map", 7},      {"wrap", 2},    {"uv_offset", 3},    {"position", 3},
};
constexpr int kFactorCount = int(std::size(kFactors));

const double kElevationsRad[] = {1.5707963267948966, 0.7853981633974483, 0.17453292519943295, 0.017453292519943295,
                                 1e-2, 1e-4, 1e-6, 0.0, -1e-3, -0.5235987755982988, -1.5707963267948966};
const double kAzimuthsRad[] = {0.0, 0.6457718232379019, 1.5707963267948966, 3.490658503988659};
const float kHeightScales[] = {0.0f, 1e-6f, 0.05f, 2.0f, 10.0f, -1.0f, NAN};
const float kReferencePlanes[] = {0.0f, 0.5f, 1.0f};
const int kSteps[] = {0, 1, 8, 1000000};
const float kUvOffsets[] = {0.0f, 1024.0f, 65536.0f};
const glm::vec2 kPositions[] = {{0.37f, 0.61f}, {0.0f, 0.0f}, {0.999f, 0.5f}};

using Row = std::array<int, kFactorCount>;

// Greedy all-pairs (AETG-style, deterministic): each new row starts from the first uncovered
// pair and picks, factor by factor, the level covering the most uncovered pairs.
std::vector<Row> allPairs() {
    std::map<std::array<int, 4>, bool> uncovered;
    for (int a = 0; a < kFactorCount; ++a)
        for (int b = a + 1; b < kFactorCount; ++b)
            for (int i = 0; i < kFactors[a].levels; ++i)
                for (int j = 0; j < kFactors[b].levels; ++j) uncovered[{a, i, b, j}] = true;
    std::vector<Row> rows;
    while (!uncovered.empty()) {
        const auto seed = uncovered.begin()->first;
        Row row;
        row.fill(-1);
        row[size_t(seed[0])] = seed[1];
        row[size_t(seed[2])] = seed[3];
        for (int f = 0; f < kFactorCount; ++f) {
            if (row[size_t(f)] >= 0) continue;
            int best = 0, bestGain = -1;
            for (int level = 0; level < kFactors[f].levels; ++level) {
                int gain = 0;
                for (int g = 0; g < kFactorCount; ++g) {
                    if (g == f || row[size_t(g)] < 0) continue;
                    const auto key = f < g ? std::array<int, 4>{f, level, g, row[size_t(g)]}
                                           : std::array<int, 4>{g, row[size_t(g)], f, level};
                    gain += int(uncovered.count(key));
                }
                if (gain > bestGain) best = level, bestGain = gain;
            }
            row[size_t(f)] = best;
        }
        for (int a = 0; a < kFactorCount; ++a)
            for (int b = a + 1; b < kFactorCount; ++b) uncovered.erase({a, row[size_t(a)], b, row[size_t(b)]});
        rows.push_back(row);
    }
    return rows;
}

// [SECTION] inputs --------------------------------------------------------------------------------
const HeightMap& mapFor(int level) {
    static std::map<int, HeightMap> maps;
    if (auto it = maps.find(level); it != maps.end()) return it->second;
    GeneratorSpec spec;
    spec.width = spec.height = 32;
    switch (level) {
        case 0: spec.name = "constant", spec.params = {{"value", 0.0}}; break;
        case 1: spec.name = "constant", spec.params = {{"value", 1.0}}; break;
        case 2: spec.name = "spikes", spec.params = {{"density", 0.05}}; break;
        case 3: spec.name = "pillars", spec.params = {{"count", 8}, {"width", 0.1}}; break;
        case 4: spec.name = "steps", spec.params = {{"count", 4}}; break;
        case 5: spec.name = "noise"; break;
        default: spec.name = "constant", spec.params = {{"value", 0.7}}, spec.width = spec.height = 1; break;
    }
    return maps.emplace(level, generateHeightMap(spec)).first->second;
}
const char* kMapNames[] = {"const0", "const1", "spikes", "pillars", "steps", "noise", "1x1"};

glm::vec3 eyeFor(const Row& row) {
    const double el = kElevationsRad[row[0]], az = kAzimuthsRad[row[2]];
    glm::vec3 e(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)), float(std::sin(el)));
    switch (row[1]) {
        case 1: return e * 1000.0f;  // unnormalised, long
        case 2: return e * 1e-3f;    // unnormalised, short
        case 3: return glm::vec3(0.0f);
        case 4: return glm::vec3(NAN, e.y, e.z);
        case 5: return glm::vec3(e.x, e.y, INFINITY);
        case 6: return glm::vec3(e.x, -INFINITY, e.z);
        default: return e;
    }
}

struct Case {
    Row row;
    TechniqueSettings settings;
    glm::vec3 eye;
    glm::vec2 To;
    const HeightMap* map;
    Wrap wrap;
};

Case makeCase(const Row& row, TechniqueKind kind) {
    Case c;
    c.row = row;
    c.settings.kind = kind;
    c.settings.heightScale = kHeightScales[row[3]];
    c.settings.referencePlane = kReferencePlanes[row[4]];
    c.settings.minSteps = c.settings.maxSteps = c.settings.refineSteps = kSteps[row[5]];
    c.settings.coneSteps = c.settings.distanceSteps = c.settings.maxmipSteps = kSteps[row[5]];
    c.map = &mapFor(row[6]);
    c.wrap = row[7] ? Wrap::Clamp : Wrap::Repeat;
    c.To = kPositions[row[9]] + glm::vec2(kUvOffsets[row[8]]);
    c.eye = eyeFor(row);
    return c;
}

std::string describe(const Case& c) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s el=%.3g rad eye_form=%d s=%g r=%g steps=%d map=%s %s To=(%.9g, %.9g)",
                  techniqueName(c.settings.kind), kElevationsRad[c.row[0]], c.row[1], c.settings.heightScale,
                  c.settings.referencePlane, kSteps[c.row[5]], kMapNames[c.row[6]], wrapName(c.wrap), c.To.x, c.To.y);
    return buf;
}

// The eye as the techniques see it: normalised when finite and non-zero.
glm::vec3 unitEye(glm::vec3 e) {
    const float len = glm::length(e);
    return std::isfinite(len) && len > 0.0f ? e / len : glm::vec3(0.0f);
}

// Rounding allowance for uv = To + offset in float: a few ulps of |uv| (the offset itself is
// exact to ~1e-6 relative).
double roundingAllowance(glm::vec2 To, double bound) {
    const double mag = std::max(std::abs(To.x), std::abs(To.y)) + bound;
    return 4.0 * double(std::nextafter(float(mag), INFINITY) - float(mag)) + 1e-5 * bound;
}

// [SECTION] the grid --------------------------------------------------------------------------------
struct Tally {
    int cases = 0, nonFinite = 0, stepViolations = 0, boundViolations = 0, backwards = 0;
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
            const TechniqueSettings s = c.settings.sanitized();
            const glm::vec3 E = unitEye(c.eye);
            const bool usable = E.z >= kMinEz;
            const glm::dvec2 off = glm::dvec2(r.uv) - glm::dvec2(c.To);
            const double offLen = glm::length(off);
            const double exy = std::hypot(double(E.x), double(E.y));

            if (!std::isfinite(r.uv.x) || !std::isfinite(r.uv.y)) {
                ++t.nonFinite;
                ADD_FAILURE() << "non-finite uv: " << describe(c);
                continue;
            }
            if (r.steps < 0 || r.steps > stepCap(c.settings)) {
                ++t.stepViolations;
                ADD_FAILURE() << r.steps << " steps > cap " << stepCap(c.settings) << ": " << describe(c);
            }
            if (!usable && tb.bound != Bound::Identity && !(r.uv == c.To && r.steps == 0)) {
                ++t.backwards;
                ADD_FAILURE() << "unusable eye must give To with 0 steps: " << describe(c);
                continue;
            }
            double bound = 0.0;
            switch (tb.bound) {
                case Bound::Identity: bound = 0.0; break;
                case Bound::ParallaxOffset: bound = s.heightScale * exy / std::max(double(E.z), double(kParallaxMinEz)); break;
                case Bound::LimitedOffset: bound = s.heightScale * exy; break;
                case Bound::OnRayInSlab:
                    bound = usable ? s.heightScale * std::max(s.referencePlane, 1.0f - s.referencePlane) * exy / E.z : 0.0;
                    break;
            }
            const double allowance = tb.bound == Bound::Identity ? 0.0 : roundingAllowance(c.To, bound);
            if (!(offLen <= bound + allowance)) {
                ++t.boundViolations;
                ADD_FAILURE() << "offset " << offLen << " > bound " << bound << " (+" << allowance << "): " << describe(c);
                continue;
            }
            if (tb.bound == Bound::OnRayInSlab && usable && offLen > allowance) {
                // On the ray: the offset is parallel to E.xy, and its height z = offset . dir / |dir|^2
                // lies in the slab (never above the entry, never below the exit: no marching backwards).
                const glm::dvec2 dir = glm::dvec2(E.x, E.y) / double(E.z);
                const double z = glm::dot(off, dir) / glm::dot(dir, dir);
                const double across = std::abs(off.x * dir.y - off.y * dir.x) / glm::length(dir);
                const double zTol = allowance / glm::length(dir);
                if (across > allowance || z > s.heightScale * (1.0 - s.referencePlane) + zTol ||
                    z < -s.heightScale * s.referencePlane - zTol) {
                    ++t.backwards;
                    ADD_FAILURE() << "off the ray or outside the slab (z " << z << ", across " << across
                                  << "): " << describe(c);
                }
            }
        }
    std::printf("[stability] %zu all-pairs cases x %d techniques\n", rows.size(), kTechniqueCount);
    int total = 0;
    for (const auto& [k, t] : tallies) {
        std::printf("[stability] %-15s cases %4d  non-finite %d  over step cap %d  bound violations %d  "
                    "backwards/off-ray %d\n",
                    techniqueName(TechniqueKind(k)), t.cases, t.nonFinite, t.stepViolations, t.boundViolations,
                    t.backwards);
        total += t.cases;
    }
    std::printf("[stability] %d technique runs\n", total);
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
// than 2% (sampling noise of a layer boundary moving across a feature).
TEST(StabilityGrid, MeanErrorDoesNotGrowWithSteps) {
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 64;
    const HeightMap map = generateHeightMap(spec);
    const ExactHitSolver solver(map, Wrap::Repeat);
    for (const TechniqueBound& tb : kBounds) {
        if (!tb.errorShrinksWithSteps) continue;
        for (double elDeg : {20.0, 5.0}) {
            double previous = INFINITY;
            for (int n : {4, 8, 16, 32, 64, 128, 256}) {
                TechniqueSettings s;
                s.kind = tb.kind;
                s.heightScale = 0.05f;
                s.minSteps = s.maxSteps = n;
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
            }
            std::printf("[stability] %-7s %4.0f deg: mean error at 256 steps %.4f texels\n", techniqueName(tb.kind),
                        elDeg, previous);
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
