// maxmip's power-of-two walk (core/variant.h bit 20, PLAB_POW2_REPEAT: shaders/techniques/maxmip.glsl
// plabMaxmipWalkPow2, for a repeat map whose sides are powers of two) draws what the general walk
// draws: on repeat maps of power-of-two sides, exact and under the footprint limit, the same pixels
// covered, every pixel's uv bit for bit, and the same fetch and iteration counts (it visits the same
// nodes in the same order). The renderer picks the walk from the map: a clamp map, or a side that is
// not a power of two, keeps the general one.
#include <gtest/gtest.h>

#include <cstring>

#include "core/generators.h"
#include "gl_fixture.h"
#include "io/scene_io.h"
#include "test_paths.h"

namespace plab::test {
namespace {

struct Case {
    const char* name;
    const char* preset;
    int lodPx;
    int mapWidth = 0;  // > 0: the preset's generator at this size instead of its own
    int mapHeight = 0;
};
constexpr Case kCases[] = {
    {"pillars", "maxmip_pillars.json", 0},
    {"pillars_lod2", "maxmip_pillars.json", 2},
    {"bricks_floor", "scenes/receding_floor.json", 0},
    {"bricks_floor_lod1", "scenes/receding_floor.json", 1},
    {"spiky_lod2", "bench/spiky.json", 2},
    // Sides of different powers of two: levels at or above the shorter side's log2 hold that side
    // whole (a tile edge crossed there leaves no parent), where a first version of the walk climbed:
    // the receding floor at 256x16 and 8x64 caught it (13 and 21 pixels with other counts).
    {"pillars_256x64", "maxmip_pillars.json", 0, 256, 64},
    {"floor_256x16", "scenes/receding_floor.json", 0, 256, 16},
    {"floor_8x64_lod2", "scenes/receding_floor.json", 2, 8, 64},
    {"spiky_128x2", "bench/spiky.json", 0, 128, 2},
};

RenderTargets draw(const LoadedScene& scene, bool pow2Walk, bool* pow2Drawn) {
    Renderer& r = glRenderer();
    r.setPow2Walk(pow2Walk);
    r.setCountCost(true);
    r.setScene(scene.preset, scene.heightMap, scene.albedo, scene.normalMap);
    *pow2Drawn = r.variant().pow2Repeat;
    r.render();
    RenderTargets t = r.readback(true);
    r.setCountCost(false);
    r.setPow2Walk(true);
    return t;
}

LoadedScene maxmipScene(const char* preset, int lodPx, int mapWidth = 0, int mapHeight = 0) {
    LoadedScene scene = loadScene(presetPath(preset));
    if (mapWidth > 0) {
        GeneratorSpec spec = scene.preset.heightMap.generator;
        spec.width = mapWidth;
        spec.height = mapHeight;
        scene.heightMap = generateHeightMap(spec);
    }
    scene.preset.technique.kind = TechniqueKind::Maxmip;
    scene.preset.technique.maxmipSteps = 1024;
    scene.preset.technique.maxmipLodPx = lodPx;
    scene.preset.renderSize = {160, 160};
    return scene;
}

class Pow2Walk : public ::testing::TestWithParam<Case> {};

TEST_P(Pow2Walk, DrawsWhatTheGeneralWalkDraws) {
    const Case& c = GetParam();
    const LoadedScene scene = maxmipScene(c.preset, c.lodPx, c.mapWidth, c.mapHeight);
    ASSERT_EQ(scene.preset.wrap, Wrap::Repeat);
    bool generalIsPow2 = true, fastIsPow2 = false;
    const RenderTargets general = draw(scene, false, &generalIsPow2);
    const RenderTargets fast = draw(scene, true, &fastIsPow2);
    EXPECT_FALSE(generalIsPow2);
    EXPECT_TRUE(fastIsPow2) << scene.heightMap.width() << "x" << scene.heightMap.height();
    long long covered = 0, coverageDiffers = 0, uvDiffers = 0, costDiffers = 0;
    const size_t n = general.uvTo.pixels.size() / 4;
    for (size_t i = 0; i < n; ++i) {
        if (general.covered(i) != fast.covered(i)) ++coverageDiffers;
        if (!general.covered(i) || !fast.covered(i)) continue;
        ++covered;
        uvDiffers += std::memcmp(&general.uvTo.pixels[i * 4], &fast.uvTo.pixels[i * 4], 2 * sizeof(float)) != 0;
        costDiffers += general.cost.pixels[i * 4] != fast.cost.pixels[i * 4] ||
                       general.cost.pixels[i * 4 + 1] != fast.cost.pixels[i * 4 + 1];
    }
    EXPECT_GT(covered, 2000);
    EXPECT_EQ(coverageDiffers, 0);
    EXPECT_EQ(uvDiffers, 0);
    EXPECT_EQ(costDiffers, 0);
    std::printf("[pow2-walk] %s: %lld pixels, %lld uv and %lld counts differ\n", c.name, covered, uvDiffers,
                costDiffers);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Pow2Walk, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

// The renderer takes the power-of-two walk only where the shader's own test (plabMaxmipPow2) holds,
// and only for maxmip.
TEST(Pow2WalkChoice, OnlyMaxmipOnARepeatMapOfPowerOfTwoSides) {
    EXPECT_TRUE(pow2RepeatWalk(TechniqueKind::Maxmip, Wrap::Repeat, 256, 64));
    EXPECT_TRUE(pow2RepeatWalk(TechniqueKind::Maxmip, Wrap::Repeat, 1, 1));
    EXPECT_FALSE(pow2RepeatWalk(TechniqueKind::Maxmip, Wrap::Clamp, 256, 256));
    EXPECT_FALSE(pow2RepeatWalk(TechniqueKind::Maxmip, Wrap::Repeat, 256, 96));
    EXPECT_FALSE(pow2RepeatWalk(TechniqueKind::Maxmip, Wrap::Repeat, 0, 256));
    EXPECT_FALSE(pow2RepeatWalk(TechniqueKind::Distance, Wrap::Repeat, 256, 256));
    bool drawn = true;
    LoadedScene clamp = maxmipScene("maxmip_pillars.json", 0);
    clamp.preset.wrap = Wrap::Clamp;
    draw(clamp, true, &drawn);
    EXPECT_FALSE(drawn);
}

}  // namespace
}  // namespace plab::test
