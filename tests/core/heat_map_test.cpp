// Heat maps built from synthetic float targets of a known scene: a constant map (B analytic), a
// grid of fragments with known answers and steps, background pixels, and a coarser error grid.
#include <cmath>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/heat_map.h"

namespace plab {
namespace {

constexpr int kW = 8, kH = 6;
constexpr double kS = 0.1, kR = 1.0, kH0 = 0.25;  // height scale, reference plane, the map's height
constexpr int kMap = 16;                          // map texels per side
const glm::vec3 kEye = glm::normalize(glm::vec3(0.6f, 0.0f, 0.8f));

// B of a fragment at To on the constant map: the ray at z = s (h0 - r).
glm::dvec2 exactUv(glm::dvec2 To) {
    const double z = kS * (kH0 - kR);
    return To + z * glm::dvec2(kEye.x, kEye.y) / double(kEye.z);
}

struct Scene {
    Image uvTo{kW, kH, 4}, eyeSteps{kW, kH, 4};
    // Pixel (x, y): To on a grid; its answer is B shifted by x * 0.5 texels along u; steps = x + y;
    // column 0 is background (NaN), as the renderer leaves it.
    Scene() {
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
                const bool bg = x == 0;
                const glm::dvec2 To(0.1 + 0.05 * x, 0.2 + 0.07 * y);
                const glm::dvec2 uv = exactUv(To) + glm::dvec2(0.5 * x / kMap, 0.0);
                const float v[8] = {float(uv.x), float(uv.y), float(To.x), float(To.y),
                                    kEye.x,      kEye.y,      kEye.z,      float(x + y)};
                for (int c = 0; c < 4; ++c) {
                    uvTo.at(x, y, c) = bg ? NAN : v[c];
                    eyeSteps.at(x, y, c) = bg ? NAN : v[4 + c];
                }
            }
    }
};

TEST(HeatMap, StepsColourEachPixelByItsStepsOverTheLegend) {
    const Scene scene;
    const HeatMapImage h = buildHeatMap(scene.eyeSteps, nullptr, {HeatMapKind::Steps, 0.0, 0.8f});
    EXPECT_DOUBLE_EQ(h.dataMax, double(kW - 1 + kH - 1));
    EXPECT_DOUBLE_EQ(h.legendMax, h.dataMax);  // auto legend: the data's maximum
    EXPECT_EQ(h.pixels, (kW - 1) * kH);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            if (x == 0) {
                EXPECT_EQ(h.rgba.at(x, y, 3), 0.0f) << "background stays transparent";
                continue;
            }
            const glm::vec3 want = heatColour((x + y) / h.legendMax);
            for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(h.rgba.at(x, y, c), want[c]);
            EXPECT_FLOAT_EQ(h.rgba.at(x, y, 3), 0.8f);
        }
}

TEST(HeatMap, ErrorAgainstTheExactHitOfAKnownScene) {
    const Scene scene;
    const HeightMap map(kMap, kMap, std::vector<float>(kMap * kMap, float(kH0)));
    const ExactHitSolver solver(map, Wrap::Repeat);
    const ExactField exact = exactField(scene.uvTo, scene.eyeSteps, solver, kS, kR, 1);
    const ErrorField errors = errorField(scene.uvTo, scene.eyeSteps, exact, kMap, kMap);
    EXPECT_EQ(errors.pixels, (kW - 1) * kH);
    EXPECT_EQ(errors.undefined, 0);
    for (int y = 0; y < kH; ++y)
        for (int x = 1; x < kW; ++x) {
            const size_t i = size_t(y) * kW + x;
            EXPECT_NEAR(errors.error[i], 0.5 * x, 2e-4) << x << "," << y;
            // Shifted along +u while the ray travels along -u (E.x > 0): short of B, undershoot.
            EXPECT_NEAR(errors.signedError[i], -0.5 * x, 2e-4);
        }
    EXPECT_TRUE(std::isnan(errors.error[0]));
    const HeatMapImage h = buildHeatMap(scene.eyeSteps, &errors, {HeatMapKind::Error, 2.0, 1.0f});
    EXPECT_DOUBLE_EQ(h.legendMax, 2.0);
    EXPECT_NEAR(h.dataMax, 0.5 * (kW - 1), 2e-4);
    const glm::vec3 mid = heatColour(0.5);  // x = 2: 1 texel of 2
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(h.rgba.at(2, 3, c), mid[c], 1e-3);
    const glm::vec3 top = heatColour(1.0);  // x = 6: 3 texels, saturated
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(h.rgba.at(6, 3, c), top[c]);
}

TEST(HeatMap, CoarseGridUsesEachCellsSamplePixel) {
    const Scene scene;
    const HeightMap map(kMap, kMap, std::vector<float>(kMap * kMap, float(kH0)));
    const ExactHitSolver solver(map, Wrap::Repeat);
    const ExactField exact = exactField(scene.uvTo, scene.eyeSteps, solver, kS, kR, 3);
    EXPECT_EQ(exact.gridWidth, 3);
    EXPECT_EQ(exact.gridHeight, 2);
    const ErrorField errors = errorField(scene.uvTo, scene.eyeSteps, exact, kMap, kMap);
    // Column 0 samples the background: cells 0..2 have no B. Columns 3..5 take column 3's error.
    for (int y = 0; y < kH; ++y) {
        EXPECT_TRUE(std::isnan(errors.error[size_t(y) * kW + 1]));
        for (int x = 3; x < 6; ++x) EXPECT_NEAR(errors.error[size_t(y) * kW + x], 1.5, 2e-4);
        for (int x = 6; x < kW; ++x) EXPECT_NEAR(errors.error[size_t(y) * kW + x], 3.0, 2e-4);
    }
    EXPECT_EQ(errors.undefined, 2 * kH);  // columns 1 and 2
    const HeatMapImage h = buildHeatMap(scene.eyeSteps, &errors, {HeatMapKind::Error, 4.0, 1.0f});
    EXPECT_EQ(h.undefined, 2 * kH);
    EXPECT_FLOAT_EQ(h.rgba.at(1, 0, 0), 0.5f);  // undefined: grey
}

TEST(HeatMap, RampIsOrderedAndClamped) {
    EXPECT_EQ(heatColour(-1.0), heatColour(0.0));
    EXPECT_EQ(heatColour(2.0), heatColour(1.0));
    EXPECT_EQ(heatColour(NAN), heatColour(0.0));
    EXPECT_LT(heatColour(0.0).r + heatColour(0.0).g, heatColour(0.75).r + heatColour(0.75).g);
}

}  // namespace
}  // namespace plab
