// Error in screen pixels (core/screen_error.h), against the worked example of docs/design.md
// "Error in screen pixels": a footprint from a uvTo target by central differences, |J^-1 duv|, and
// the singular footprint of a silhouette left undefined.
#include <cmath>

#include <gtest/gtest.h>

#include "core/screen_error.h"

namespace plab::test {
namespace {

// A uvTo target whose To is an affine function of the pixel: To = origin + x * dx + y * dy.
Image affineTargets(int w, int h, glm::dvec2 origin, glm::dvec2 dx, glm::dvec2 dy) {
    Image t(w, h, 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec2 To = origin + double(x) * dx + double(y) * dy;
            t.at(x, y, 0) = float(To.x);
            t.at(x, y, 1) = float(To.y);
            t.at(x, y, 2) = float(To.x);
            t.at(x, y, 3) = float(To.y);
        }
    return t;
}

// The docs' worked example: a 512 x 512 view of one tile of a 256 x 256 map, seen at 30 degrees
// elevation (orthographic, the tilt along v): a pixel covers 1/512 of u and 1/(512 sin 30) =
// 1/256 of v. A technique off by one texel (1/256 uv) along u is 2 px off on screen; along v,
// 1 px; both at once, sqrt(5) px.
TEST(ScreenError, TheDesignPagesWorkedExample) {
    const Image t = affineTargets(16, 16, {0.25, 0.25}, {1.0 / 512.0, 0.0}, {0.0, 1.0 / 256.0});
    const auto J = footprintAt(t, 7, 9);
    ASSERT_TRUE(J);
    EXPECT_NEAR((*J)[0][0], 1.0 / 512.0, 1e-9);
    EXPECT_NEAR((*J)[1][1], 1.0 / 256.0, 1e-9);
    EXPECT_NEAR(*errorPixels(*J, {1.0 / 256.0, 0.0}), 2.0, 1e-4);
    EXPECT_NEAR(*errorPixels(*J, {0.0, 1.0 / 256.0}), 1.0, 1e-4);
    EXPECT_NEAR(*errorPixels(*J, {1.0 / 256.0, 1.0 / 256.0}), std::sqrt(5.0), 1e-4);
    // A rotated footprint: the same distances (|J^-1 duv| is a length on screen).
    const double c = std::cos(0.7), s = std::sin(0.7);
    const Image r = affineTargets(16, 16, {0.5, 0.5}, {c / 512.0, s / 512.0}, {-s / 256.0, c / 256.0});
    const auto Jr = footprintAt(r, 8, 8);
    ASSERT_TRUE(Jr);
    EXPECT_NEAR(*errorPixels(*Jr, {c / 256.0, s / 256.0}), 2.0, 1e-3);
}

TEST(ScreenError, EdgesUseOneSidedDifferencesAndIsolatedPixelsHaveNone) {
    Image t = affineTargets(8, 8, {0.0, 0.0}, {0.01, 0.0}, {0.0, 0.02});
    const auto corner = footprintAt(t, 0, 0);  // one-sided at the image's edge
    ASSERT_TRUE(corner);
    EXPECT_NEAR((*corner)[0][0], 0.01, 1e-7);
    EXPECT_NEAR((*corner)[1][1], 0.02, 1e-7);
    for (int c = 0; c < 4; ++c) {
        t.at(3, 4, c) = NAN;  // background around (4, 4) along x
        t.at(5, 4, c) = NAN;
    }
    EXPECT_FALSE(footprintAt(t, 4, 4));  // no neighbour along x
    EXPECT_FALSE(footprintAt(t, 3, 4));  // background
}

TEST(ScreenError, ASingularFootprintIsUndefined) {
    // Seen edge-on: both derivatives along the same uv direction (det J = 0).
    const glm::dmat2 edgeOn(glm::dvec2(0.01, 0.0), glm::dvec2(0.02, 0.0));
    EXPECT_FALSE(errorPixels(edgeOn, {0.001, 0.0}));
    EXPECT_FALSE(errorPixels(glm::dmat2(0.0), {0.001, 0.0}));
    EXPECT_FALSE(errorPixels(glm::dmat2(NAN), {0.001, 0.0}));
    // Nearly edge-on but resolvable: defined.
    EXPECT_TRUE(errorPixels(glm::dmat2(glm::dvec2(0.01, 0.0), glm::dvec2(0.0, 0.0001)), {0.0, 0.0001}));
}

}  // namespace
}  // namespace plab::test
