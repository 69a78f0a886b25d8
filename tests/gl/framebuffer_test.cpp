// The renderer's targets are allocated at the largest frame drawn so far and smaller frames use
// their lower-left corner (app/gl/renderer.cpp ensureFramebuffer): the editor's reduced frames
// change the size every frame. A frame drawn into the corner of larger targets must be the frame a
// renderer of exactly that size draws, in every target, and nothing of the larger frame before it
// may show through.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "gl_fixture.h"

namespace plab::test {
namespace {

// Bitwise equal, NaN (a background pixel's uv) equal to NaN.
void expectSameImage(const Image& a, const Image& b, const char* what) {
    ASSERT_EQ(a.width, b.width) << what;
    ASSERT_EQ(a.height, b.height) << what;
    ASSERT_EQ(a.channels, b.channels) << what;
    size_t differing = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const float x = a.pixels[i], y = b.pixels[i];
        if (!(x == y || (std::isnan(x) && std::isnan(y)))) ++differing;
    }
    EXPECT_EQ(differing, 0u) << what << ": values differ";
}

TEST(Framebuffer, ASmallerFrameInLargerTargetsIsTheFrameOfItsOwnSize) {
    const glm::ivec2 small{70, 46}, large{120, 90};
    Preset p = makePreset(TechniqueKind::Pom, "bricks", MeshKind::Plane, 35.0f, 0.06f, 1.0f, small);
    p.effects = {"lighting"};
    const HeightMap map = generateHeightMap(p.heightMap.generator);
    const Image albedo = deriveAlbedo(map);

    // A renderer that only ever drew this size.
    glContext();
    Renderer fresh(std::string(PLAB_SOURCE_DIR) + "/shaders");
    fresh.setScene(p, map, albedo);
    fresh.setCountCost(true);
    fresh.render(true);
    const RenderTargets want = fresh.readback(true);

    // The shared renderer draws a larger frame from another view first, then the small one.
    Renderer& r = glRenderer();
    Preset big = p;
    big.renderSize = large;
    big.camera.elevationDeg = 70.0f;
    r.setScene(big, map, albedo);
    r.setCountCost(true);
    r.render(true);
    EXPECT_EQ(r.framebufferSize(), large);
    r.setView(p);
    r.render(true);
    EXPECT_EQ(r.framebufferSize(), small);
    const RenderTargets got = r.readback(true);
    r.setCountCost(false);

    expectSameImage(got.color, want.color, "color");
    expectSameImage(got.uvTo, want.uvTo, "uv");
    expectSameImage(got.eyeSteps, want.eyeSteps, "eye and steps");
    expectSameImage(got.cost, want.cost, "cost");
    expectSameImage(got.depth, want.depth, "depth");
}

}  // namespace
}  // namespace plab::test
