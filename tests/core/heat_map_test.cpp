// Heat maps built from synthetic float targets of a known scene: a constant map (B analytic), a
// grid of fragments with known answers and steps, background pixels, and a coarser error grid; and
// the same error heat map built band by band (as the editor's worker fills it), and cancelled.
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/generators.h"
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

// The same field in screen pixels: the scene's To moves 0.05 uv per pixel along x and 0.07 along y
// (J = diag(0.05, 0.07)), and pixel x's answer is 0.5 x texels = x / 32 uv off along u, so its
// error is (x / 32) / 0.05 = 0.625 x px; a heat map in px colours by it.
TEST(HeatMap, ErrorInScreenPixelsThroughEachPixelsFootprint) {
    const Scene scene;
    HeightMap map(kMap, kMap, std::vector<float>(size_t(kMap) * kMap, float(kH0)));
    const ExactHitSolver solver(map, Wrap::Repeat);
    const ExactField exact = exactField(scene.uvTo, scene.eyeSteps, solver, kS, kR);
    const ErrorField errors = errorField(scene.uvTo, scene.eyeSteps, exact, kMap, kMap);
    int checked = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 1; x < kW; ++x) {  // column 0 is background; column 1's footprint is one-sided
            const float px = errors.errorPx[size_t(y) * kW + size_t(x)];
            ASSERT_TRUE(std::isfinite(px)) << x << "," << y;
            EXPECT_NEAR(px, 0.625 * x, 1e-3 * (1.0 + x)) << x << "," << y;
            ++checked;
        }
    EXPECT_EQ(checked, kH * (kW - 1));
    EXPECT_EQ(errors.undefinedPx, 0);
    const HeatMapImage img = buildHeatMap(scene.eyeSteps, &errors, {HeatMapKind::ErrorPx, 0.0, 1.0f});
    EXPECT_NEAR(img.dataMax, 0.625 * (kW - 1), 1e-2);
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

// A scene where B varies: a noise map, To over two tiles, E turning across the image, a
// background corner; the technique's answer is To shifted by a varying fraction of the way to B.
struct VariedScene {
    static constexpr int kWidth = 37, kHeight = 23;
    HeightMap map;
    Image uvTo{kWidth, kHeight, 4}, eyeSteps{kWidth, kHeight, 4};
    VariedScene() {
        GeneratorSpec spec;
        spec.name = "noise";
        spec.width = spec.height = 32;
        map = generateHeightMap(spec);
        for (int y = 0; y < kHeight; ++y)
            for (int x = 0; x < kWidth; ++x) {
                const bool bg = x + y < 4;
                const glm::vec3 E = glm::normalize(glm::vec3(0.7f - 0.03f * x, 0.2f + 0.02f * y, 0.35f + 0.01f * y));
                const glm::vec2 To(0.05f * x, 0.09f * y);
                const glm::vec2 uv = To + (0.02f + 0.001f * float(x * y)) * glm::vec2(-E.x, -E.y);
                const float v[8] = {uv.x, uv.y, To.x, To.y, E.x, E.y, E.z, float(x)};
                for (int c = 0; c < 4; ++c) {
                    uvTo.at(x, y, c) = bg ? NAN : v[c];
                    eyeSteps.at(x, y, c) = bg ? NAN : v[4 + c];
                }
            }
    }
};

bool sameFloat(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// The editor fills the error heat map a band of grid rows at a time on a worker: once done it is
// the synchronous one exactly (colours, errors, counts, legend), and a row once final never
// changes afterwards. Every stride, band height and legend mode.
struct BandsCase {
    const char* name;
    int stride, gridRowsPerStep;
    double legendMax;  // 0: automatic (nothing is coloured before the last band)
    bool px = false;   // the map in screen pixels (HeatMapKind::ErrorPx)
};
class HeatMapBands : public ::testing::TestWithParam<BandsCase> {};

TEST_P(HeatMapBands, OnceDoneEqualTheSynchronousHeatMapAndFinalRowsStayFinal) {
    const BandsCase c = GetParam();
    const VariedScene scene;
    const ExactHitSolver solver(scene.map, Wrap::Repeat);
    const HeatMapOptions options{c.px ? HeatMapKind::ErrorPx : HeatMapKind::Error, c.legendMax, 0.7f};
    const ExactField exact = exactField(scene.uvTo, scene.eyeSteps, solver, 0.08, 1.0, c.stride);
    const ErrorField errors = errorField(scene.uvTo, scene.eyeSteps, exact, 32, 32);
    const HeatMapImage want = buildHeatMap(scene.eyeSteps, &errors, options);
    ASSERT_GT(want.pixels, 300) << "a scene with errors to colour";

    ErrorHeatMapBands bands(scene.uvTo, scene.eyeSteps, 0.08, 1.0, c.stride, 32, 32, options);
    std::vector<Image> snapshots;  // the image after each step
    std::vector<int> finalRows;
    while (!bands.done()) {
        const int rows = bands.step(solver, c.gridRowsPerStep);
        EXPECT_EQ(rows, bands.rowsFinal());
        if (!finalRows.empty()) {
            EXPECT_GE(rows, finalRows.back());
        }
        finalRows.push_back(rows);
        snapshots.push_back(bands.image().rgba);
    }
    EXPECT_EQ(bands.rowsFinal(), VariedScene::kHeight);
    EXPECT_GT(finalRows.size(), c.gridRowsPerStep < exact.gridHeight ? 1u : 0u);
    const Image& got = bands.image().rgba;
    for (size_t i = 0; i < want.rgba.pixels.size(); ++i) ASSERT_EQ(got.pixels[i], want.rgba.pixels[i]) << i;
    for (size_t i = 0; i < errors.error.size(); ++i) {
        ASSERT_TRUE(sameFloat(bands.errors().error[i], errors.error[i])) << i;
        ASSERT_TRUE(sameFloat(bands.errors().signedError[i], errors.signedError[i])) << i;
        ASSERT_TRUE(sameFloat(bands.errors().errorPx[i], errors.errorPx[i])) << i;
    }
    EXPECT_EQ(bands.errors().pixels, errors.pixels);
    EXPECT_EQ(bands.errors().undefined, errors.undefined);
    EXPECT_EQ(bands.image().pixels, want.pixels);
    EXPECT_EQ(bands.image().undefined, want.undefined);
    EXPECT_EQ(bands.image().dataMax, want.dataMax);
    EXPECT_EQ(bands.image().legendMax, want.legendMax);
    // A row final after step k already held its final colours then.
    const size_t rowFloats = size_t(VariedScene::kWidth) * 4;
    for (size_t k = 0; k < snapshots.size(); ++k)
        for (size_t i = 0; i < size_t(finalRows[k]) * rowFloats; ++i)
            ASSERT_EQ(snapshots[k].pixels[i], got.pixels[i]) << "step " << k << " float " << i;
    if (c.legendMax <= 0.0) {
        EXPECT_EQ(finalRows.front(), finalRows.size() == 1 ? VariedScene::kHeight : 0);
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, HeatMapBands,
                         ::testing::Values(BandsCase{"stride1_band1_fixed", 1, 1, 4.0},
                                           BandsCase{"stride2_band3_fixed", 2, 3, 2.0},
                                           BandsCase{"stride3_band2_auto", 3, 2, 0.0},
                                           BandsCase{"stride1_oneband_fixed", 1, 1000, 4.0},
                                           BandsCase{"stride5_band1_auto", 5, 1, 0.0},
                                           BandsCase{"stride2_band3_px", 2, 3, 2.0, true},
                                           BandsCase{"stride1_band1_px_auto", 1, 1, 0.0, true}),
                         [](const auto& param) { return std::string(param.param.name); });

// A set cancel flag stops the computation at once (WorkCancelled): the synchronous field computes
// nothing, and the bands keep the rows finished before it and go on from there once cleared.
TEST(HeatMapBands, ACancelStopsTheWorkAndKeepsTheRowsDone) {
    const VariedScene scene;
    const ExactHitSolver solver(scene.map, Wrap::Repeat);
    std::atomic<bool> cancel{true};
    std::atomic<float> progress{0.0f};
    EXPECT_THROW(exactField(scene.uvTo, scene.eyeSteps, solver, 0.08, 1.0, 1, WorkControl{&cancel, &progress}),
                 WorkCancelled);
    EXPECT_EQ(progress.load(), 0.0f);

    const HeatMapOptions options{HeatMapKind::Error, 4.0, 1.0f};
    ErrorHeatMapBands bands(scene.uvTo, scene.eyeSteps, 0.08, 1.0, 1, 32, 32, options);
    cancel = false;
    const int rows = bands.step(solver, 2, WorkControl{&cancel, &progress});
    EXPECT_EQ(rows, 2);
    EXPECT_FLOAT_EQ(progress.load(), 2.0f / VariedScene::kHeight);
    cancel = true;
    EXPECT_THROW(bands.step(solver, 2, WorkControl{&cancel, &progress}), WorkCancelled);
    EXPECT_EQ(bands.rowsFinal(), 2);
    EXPECT_EQ(bands.gridRowsDone(), 2);
    EXPECT_FALSE(bands.done());
    cancel = false;
    while (!bands.done()) bands.step(solver, 5, WorkControl{&cancel, &progress});
    EXPECT_EQ(progress.load(), 1.0f);
    const ErrorField errors = errorField(scene.uvTo, scene.eyeSteps,
                                         exactField(scene.uvTo, scene.eyeSteps, solver, 0.08, 1.0, 1), 32, 32);
    const HeatMapImage want = buildHeatMap(scene.eyeSteps, &errors, options);
    EXPECT_EQ(bands.image().rgba.pixels, want.rgba.pixels);
    EXPECT_EQ(bands.errors().pixels, errors.pixels);
}

}  // namespace
}  // namespace plab
