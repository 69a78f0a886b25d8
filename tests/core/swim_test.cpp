// Texture swim (core/swim.h) against what is known in closed form. On a constant map of height h0,
// B = To + z E.xy / E.z with z = s (h0 - r): as the elevation theta rises (azimuth phi held),
// d(cot theta)/d theta = -1 / sin^2 theta, so mB = -z / sin^2 theta (cos phi, sin phi) per radian.
// Flat shows none of it (all flattening, no swim); parallax, exact there, neither; offset
// limiting (uv = To + z E.xy) moves along mB but by sin^3 theta of it: flattening, no swim; the
// exact maxmip neither, on any map.
#include <cmath>

#include <gtest/gtest.h>

#include "core/generators.h"
#include "core/screen_error.h"
#include "core/swim.h"

namespace plab::test {
namespace {

constexpr double kS = 0.06, kR = 1.0, kH0 = 0.4;
constexpr int kN = 64;

glm::vec3 eyeAt(double thetaDeg, double phiDeg) {
    const double t = thetaDeg * M_PI / 180.0, p = phiDeg * M_PI / 180.0;
    return glm::vec3(float(std::cos(t) * std::cos(p)), float(std::cos(t) * std::sin(p)), float(std::sin(t)));
}

TechniqueSettings settingsFor(TechniqueKind kind) {
    TechniqueSettings s;
    s.kind = kind;
    s.heightScale = float(kS);
    s.referencePlane = float(kR);
    return s;
}

TEST(Swim, OnAConstantMapTheTrueMotionIsKnownAndEachTechniquesShareOfIt) {
    const HeightMap map(kN, kN, std::vector<float>(size_t(kN) * kN, float(kH0)));
    const ExactHitSolver solver(map, Wrap::Repeat);
    const double z = kS * (kH0 - kR);
    for (double theta : {20.0, 40.0, 60.0})
        for (double phi : {30.0, 200.0}) {
            SCOPED_TRACE(std::to_string(theta) + " deg, azimuth " + std::to_string(phi));
            const glm::vec3 E = eyeAt(theta, phi);
            const double t = theta * M_PI / 180.0, p = phi * M_PI / 180.0;
            const glm::dvec2 mB = -z / (std::sin(t) * std::sin(t)) * glm::dvec2(std::cos(p), std::sin(p)) * (M_PI / 180.0);
            const glm::vec2 To(0.37f, 0.61f);
            for (TechniqueKind k : {TechniqueKind::Flat, TechniqueKind::Parallax, TechniqueKind::OffsetLimited,
                                    TechniqueKind::Maxmip}) {
                const TechniqueSettings s = settingsFor(k);
                const TechniqueResources res = techniqueResources(s, map, Wrap::Repeat);
                const auto m = viewMotion(s, map, Wrap::Repeat, res, solver, To, E);
                ASSERT_TRUE(m);
                // The central difference of cot over +-0.5 degree is within 1e-4 relative of d cot.
                EXPECT_NEAR(glm::length(m->exact - mB), 0.0, 2e-3 * glm::length(mB)) << techniqueName(k);
                const SwimSplit split = swimTexels(*m, kN, kN);
                const double bTexels = glm::length(mB * double(kN));
                switch (k) {
                    case TechniqueKind::Flat:
                        EXPECT_NEAR(split.swim, 0.0, 1e-9);
                        EXPECT_NEAR(split.flattening, bTexels, 2e-3 * bTexels);
                        break;
                    case TechniqueKind::OffsetLimited: {
                        const double share = std::pow(std::sin(t), 3.0);  // |d(z cos theta)| / |mB|
                        EXPECT_NEAR(split.swim, 0.0, 1e-3 * bTexels);
                        EXPECT_NEAR(split.flattening, (1.0 - share) * bTexels, 5e-3 * bTexels);
                        break;
                    }
                    default:  // parallax (exact on a constant map) and maxmip
                        EXPECT_NEAR(split.swim, 0.0, 1e-3 * bTexels) << techniqueName(k);
                        EXPECT_NEAR(split.flattening, 0.0, 1e-3 * bTexels) << techniqueName(k);
                }
            }
        }
}

TEST(Swim, SplitAndPixelsFollowTheDefinition) {
    // Against the true motion (1, 0): along it past 1 is k = 1 and the rest swim; against it, all
    // flattening plus its own length as swim; across it, half the flattening in k = 0.
    EXPECT_NEAR(splitSwim({1.5, 0.0}, {1.0, 0.0}).swim, 0.5, 1e-12);
    EXPECT_NEAR(splitSwim({1.5, 0.0}, {1.0, 0.0}).flattening, 0.0, 1e-12);
    EXPECT_NEAR(splitSwim({-0.5, 0.0}, {1.0, 0.0}).flattening, 1.0, 1e-12);
    EXPECT_NEAR(splitSwim({-0.5, 0.0}, {1.0, 0.0}).swim, 0.5, 1e-12);
    EXPECT_NEAR(splitSwim({0.0, 2.0}, {1.0, 0.0}).swim, 2.0, 1e-12);
    EXPECT_NEAR(splitSwim({0.0, 0.0}, {0.0, 0.0}).swim, 0.0, 1e-12);
    // In pixels through J = diag(1/512, 1/256): 1/256 uv per degree along u is 2 px per degree.
    ViewMotion m;
    m.technique = {0.0, 0.0};
    m.exact = {1.0 / 256.0, 0.0};
    const auto px = swimPixels(m, glm::dmat2(glm::dvec2(1.0 / 512.0, 0.0), glm::dvec2(0.0, 1.0 / 256.0)));
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->flattening, 2.0, 1e-9);
    EXPECT_FALSE(swimPixels(m, glm::dmat2(0.0)));
}

TEST(Swim, TheExactTechniqueNeitherSwimsNorFlattensOnRealRelief) {
    GeneratorSpec g;
    g.name = "bricks";
    g.width = g.height = 64;
    const HeightMap map = generateHeightMap(g);
    const ExactHitSolver solver(map, Wrap::Repeat);
    const TechniqueSettings s = settingsFor(TechniqueKind::Maxmip);
    const TechniqueResources res = techniqueResources(s, map, Wrap::Repeat);
    int rays = 0, small = 0;
    for (int i = 0; i < 200; ++i) {
        const glm::vec2 To(float(std::fmod(0.123 + i * 0.618034, 1.0)), float(std::fmod(0.456 + i * 0.414214, 1.0)));
        const auto m = viewMotion(s, map, Wrap::Repeat, res, solver, To, eyeAt(35.0, 30.0));
        if (!m) continue;
        ++rays;
        const SwimSplit split = swimTexels(*m, 64, 64);
        // Across a discontinuity B jumps between the two tilts: both answers jump alike, so the
        // difference stays small unless the two sides straddle an edge differently (rare).
        small += split.swim < 1e-2 && split.flattening < 1e-2;
    }
    EXPECT_GE(rays, 190);
    EXPECT_GE(small, rays * 95 / 100);
}

TEST(Swim, NoMotionWhereTheViewCannotTilt) {
    const HeightMap map(8, 8, std::vector<float>(64, 0.5f));
    const ExactHitSolver solver(map, Wrap::Repeat);
    const TechniqueSettings s = settingsFor(TechniqueKind::Pom);
    const TechniqueResources res;
    EXPECT_FALSE(viewMotion(s, map, Wrap::Repeat, res, solver, {0.5f, 0.5f}, {0.0f, 0.0f, 1.0f}));   // zenith
    EXPECT_FALSE(viewMotion(s, map, Wrap::Repeat, res, solver, {0.5f, 0.5f}, eyeAt(0.3, 10.0)));     // horizon
    EXPECT_FALSE(viewMotion(s, map, Wrap::Repeat, res, solver, {0.5f, 0.5f}, {0.0f, 0.0f, -1.0f}));  // behind
}

// The swim field (the editor's swim heat map) of a frame's targets: an orthographic-like 24 x 16
// view of a constant map at 40 degrees (To = (x, y) / 64, one texel a pixel), a background column.
// Flat and the exact parallax swim 0 at every sample; offset limiting too (it only flattens);
// background samples are left NaN and not counted; a pixel takes its grid cell's value.
TEST(Swim, TheFieldOfAFrameIsEachSamplesSwimInPixels) {
    const HeightMap map(kN, kN, std::vector<float>(size_t(kN) * kN, float(kH0)));
    const ExactHitSolver solver(map, Wrap::Repeat);
    const int W = 24, H = 16;
    Image uvTo(W, H, 4), eyeSteps(W, H, 4);
    const glm::vec3 E = eyeAt(40.0, 30.0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const bool background = x == 8;
            const float u = float(x) / 64.0f, v = float(y) / 64.0f, nan = NAN;
            const float to[4] = {u, v, u, v}, es[4] = {E.x, E.y, E.z, 0.0f};
            for (int c = 0; c < 4; ++c) {
                uvTo.at(x, y, c) = background ? nan : to[c];
                eyeSteps.at(x, y, c) = background ? nan : es[c];
            }
        }
    for (TechniqueKind k : {TechniqueKind::Flat, TechniqueKind::Parallax, TechniqueKind::OffsetLimited}) {
        SCOPED_TRACE(techniqueName(k));
        const TechniqueSettings s = settingsFor(k);
        const SwimField f = swimField(uvTo, eyeSteps, s, map, Wrap::Repeat, {}, solver, 4);
        EXPECT_EQ(f.gridWidth, 6);
        EXPECT_EQ(f.gridHeight, 4);
        EXPECT_EQ(f.samples, 5 * 4);  // column 8 (grid column 2) is background
        EXPECT_EQ(f.undefined, 0);
        for (int gy = 0; gy < f.gridHeight; ++gy)
            for (int gx = 0; gx < f.gridWidth; ++gx) {
                const float v = f.swimPx[size_t(gy) * 6 + size_t(gx)];
                if (gx == 2) EXPECT_TRUE(std::isnan(v));
                else EXPECT_NEAR(v, 0.0f, 1e-3f) << gx << "," << gy;
            }
        EXPECT_EQ(f.at(13, 9), f.swimPx[size_t(2) * 6 + 3]);
    }
    // Plain parallax on noise swims, in pixels as the probe measures it at the same point.
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = kN;
    const HeightMap noise = generateHeightMap(spec);
    const ExactHitSolver noiseSolver(noise, Wrap::Repeat);
    const TechniqueSettings p = settingsFor(TechniqueKind::Parallax);
    const SwimField f = swimField(uvTo, eyeSteps, p, noise, Wrap::Repeat, {}, noiseSolver, 4);
    double most = 0.0;
    for (float v : f.swimPx)
        if (std::isfinite(v)) most = std::max(most, double(v));
    EXPECT_GT(most, 1e-3);
    const glm::dmat2 J = *footprintAt(uvTo, 12, 8);
    const auto m = viewMotion(p, noise, Wrap::Repeat, {}, noiseSolver, {12.0f / 64.0f, 8.0f / 64.0f}, E, 0.5,
                              footprintOf(J));
    ASSERT_TRUE(m);
    EXPECT_FLOAT_EQ(f.at(12, 8), float(swimPixels(*m, J)->swim));
}

}  // namespace
}  // namespace plab::test
