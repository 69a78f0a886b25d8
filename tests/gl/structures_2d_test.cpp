// The structures-2D variant (core/variant.h bit 18, PLAB_STRUCTURES_2D: the max pyramid in an RG32F
// 2D texture read by texelFetch, the patch corners by four texelFetch instead of a textureGather;
// what plab export gives GLSL ES 3.00) draws what the default variant draws: on maxmip and distance
// scenes, repeat and clamp, the same pixels covered, each pixel's uv within the twin tolerance
// (1e-3 texels) of the default program's, and the same fetch and iteration counts (the gather and
// its four texelFetch count as one fetch). The CPU twin is untouched: it is the reference of both.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/max_pyramid.h"
#include "gl_fixture.h"
#include "io/scene_io.h"
#include "test_paths.h"

namespace plab::test {
namespace {

constexpr double kTwinTolTexels = 1e-3;  // tests/gl/twin_test.cpp

struct Case {
    const char* name;
    const char* preset;
    Wrap wrap;
};
constexpr Case kCases[] = {
    {"maxmip_repeat", "maxmip_pillars.json", Wrap::Repeat},
    {"maxmip_clamp", "maxmip_pillars.json", Wrap::Clamp},
    {"distance_repeat", "distance_bumps.json", Wrap::Repeat},
    {"distance_clamp", "distance_bumps.json", Wrap::Clamp},
};

RenderTargets draw(const LoadedScene& scene, bool structures2D) {
    Renderer& r = glRenderer();
    r.setStructures2D(structures2D);
    r.setCountCost(true);
    r.setScene(scene.preset, scene.heightMap, scene.albedo, scene.normalMap);
    EXPECT_EQ(r.variant().structures2D, structures2D);
    r.render();
    RenderTargets t = r.readback(true);
    r.setCountCost(false);
    r.setStructures2D(false);
    return t;
}

class Structures2D : public ::testing::TestWithParam<Case> {};

TEST_P(Structures2D, AgreesWithTheDefaultVariantPixelForPixel) {
    const Case& c = GetParam();
    LoadedScene scene = loadScene(presetPath(c.preset));
    scene.preset.wrap = c.wrap;
    scene.preset.renderSize = {160, 160};
    const RenderTargets base = draw(scene, false);
    const RenderTargets es = draw(scene, true);
    const int W = scene.heightMap.width(), H = scene.heightMap.height();
    long long covered = 0, coverageDiffers = 0, beyond = 0, costDiffers = 0;
    double worst = 0.0;
    const size_t n = base.uvTo.pixels.size() / 4;
    for (size_t i = 0; i < n; ++i) {
        if (base.covered(i) != es.covered(i)) ++coverageDiffers;
        if (!base.covered(i) || !es.covered(i)) continue;
        ++covered;
        const double d = texelDistance(double(es.uvTo.pixels[i * 4]) - base.uvTo.pixels[i * 4],
                                       double(es.uvTo.pixels[i * 4 + 1]) - base.uvTo.pixels[i * 4 + 1], W, H);
        worst = std::max(worst, d);
        beyond += d > kTwinTolTexels;
        costDiffers += es.cost.pixels[i * 4] != base.cost.pixels[i * 4] ||
                       es.cost.pixels[i * 4 + 1] != base.cost.pixels[i * 4 + 1];
    }
    EXPECT_GT(covered, 2000);
    EXPECT_EQ(coverageDiffers, 0);
    EXPECT_EQ(beyond, 0) << "worst " << worst << " texels";
    EXPECT_EQ(costDiffers, 0);
    std::printf("[structures-2d] %s: %lld pixels, worst %.3g texels\n", c.name, covered, worst);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Structures2D, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

// The row width of the pyramid's 2D texture is one number in C++ and GLSL.
TEST(Structures2DLayout, RowWidthMatchesTheShader) {
    std::ifstream in(std::string(PLAB_SOURCE_DIR) + "/shaders/common/structures.glsl");
    std::stringstream text;
    text << in.rdbuf();
    std::smatch m;
    const std::string s = text.str();
    ASSERT_TRUE(std::regex_search(s, m, std::regex(R"(#define PLAB_PYRAMID_ROW_TEXELS (\d+))")));
    EXPECT_EQ(std::stoi(m[1].str()), kPyramidRowTexels);
}

}  // namespace
}  // namespace plab::test
