// GPU/CPU agreement: for each technique over several scenes, the shader writes its uv with the
// fragment's To and E beside it (float targets); the CPU twin (the same GLSL source compiled as
// C++) runs on exactly those inputs and must land on the same uv.
//
// Tolerance: kTwinTolTexels = 1e-3 texels. Both sides fetch heights bilinearly in float (llvmpipe
// filters R32F to ~1e-7); what remains is float rounding in the march arithmetic (GLSL on llvmpipe
// may fuse multiply-adds and divides differently), a few ulps of uv = To + dir*z, measured at most 7e-5 texels on a
// 64^2 map for the rays here. Every covered pixel is compared; none is dropped. Separately, the two
// sides must take the same number of steps, except for cone and distance, whose early exits compare
// a distance to the relief against a threshold, which a last-ulp difference can flip without
// moving the answer (measured: cone 33 of 5877 and 12 of 4556 pixels, distance 1 of 5363, each
// within the uv tolerance): kMaxStepMismatchFraction bounds those two. The portable cost is
// compared the same way: fetches and loop passes (the renderer's cost target) must match too.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/generators.h"
#include "core/technique.h"
#include "gl_fixture.h"

namespace plab::test {
namespace {

constexpr double kTwinTolTexels = 1e-3;
constexpr double kMaxStepMismatchFraction = 0.01;

struct TwinCase {
    const char* name;
    TechniqueKind technique;
    const char* generator;
    MeshKind mesh;
    float elevationDeg;
    float referencePlane;
    // The map (0: the generator's 64 x 64) and its wrap: maxmip's pyramid layout differs per level
    // in width and height only on a map that is not square, and its clamp cells only under clamp.
    glm::ivec2 mapSize{0, 0};
    Wrap wrap = Wrap::Repeat;
    // The footprint limits (0: off); the twin is given the GPU's footprint input at each pixel.
    int layersPerPx = 0;
    int maxmipLodPx = 0;
    int filterReads = 0;
};

std::string caseName(const testing::TestParamInfo<TwinCase>& info) { return info.param.name; }

class TwinAgreement : public testing::TestWithParam<TwinCase> {};

TEST_P(TwinAgreement, EveryPixelMatchesTheCpuTwin) {
    const TwinCase& c = GetParam();
    Preset preset = makePreset(c.technique, c.generator, c.mesh, c.elevationDeg, 0.06f, c.referencePlane);
    if (c.mapSize.x > 0) {
        preset.heightMap.generator.width = c.mapSize.x;
        preset.heightMap.generator.height = c.mapSize.y;
    }
    preset.wrap = c.wrap;
    preset.technique.layersPerPx = c.layersPerPx;
    preset.technique.maxmipLodPx = c.maxmipLodPx;
    preset.technique.filterReads = c.filterReads;
    const HeightMap map = generateHeightMap(preset.heightMap.generator);
    Renderer& r = glRenderer();
    r.setScene(preset, map, deriveAlbedo(map));
    r.setCountCost(true);
    r.render();
    const RenderTargets t = r.readback(true);
    r.setCountCost(false);
    ASSERT_FALSE(t.footprint.pixels.empty()) << "the footprint target was not read back";

    const TechniqueResources resources = techniqueResources(preset.technique, map, preset.wrap);
    std::vector<double> errors;
    int flipped = 0, covered = 0;
    double worstFlip = 0.0;
    for (int y = 0; y < t.uvTo.height; ++y)
        for (int x = 0; x < t.uvTo.width; ++x) {
            if (!t.covered(x, y)) continue;  // background
            const float gx = t.uvTo.at(x, y, 0);
            ++covered;
            const glm::vec2 gpuUv(gx, t.uvTo.at(x, y, 1));
            const glm::vec2 To(t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3));
            const glm::vec3 E(t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1), t.eyeSteps.at(x, y, 2));
            const int gpuSteps = int(t.eyeSteps.at(x, y, 3));
            const int gpuFetches = int(t.cost.at(x, y, 0)), gpuIterations = int(t.cost.at(x, y, 1));
            const TechniqueResult cpu =
                runTechnique(preset.technique, map, preset.wrap, To, E, resources, t.techniqueFootprint(x, y));
            const double e = texelDistance(double(cpu.uv.x) - gpuUv.x, double(cpu.uv.y) - gpuUv.y, map.width(),
                                           map.height());
            ASSERT_TRUE(std::isfinite(e)) << "pixel " << x << "," << y;
            // The same steps, fetches and loop passes (the portable cost), or a counted flip.
            if (cpu.steps != gpuSteps || cpu.fetches != gpuFetches || cpu.iterations != gpuIterations) {
                ++flipped;
                worstFlip = std::max(worstFlip, e);
            }
            errors.push_back(e);
        }
    ASSERT_GT(covered, t.uvTo.width * t.uvTo.height / 8) << "the mesh barely covers the image";
    std::sort(errors.begin(), errors.end());
    const double maxErr = errors.empty() ? 0.0 : errors.back();
    const double p99 = errors.empty() ? 0.0 : errors[size_t(0.99 * double(errors.size() - 1))];
    std::printf("[twin] %-28s pixels %6d  max %.2e  p99 %.2e texels  flipped %d (worst %.3f texels)\n", c.name,
                covered, maxErr, p99, flipped, worstFlip);
    EXPECT_LE(maxErr, kTwinTolTexels);
    if (c.technique == TechniqueKind::Cone || c.technique == TechniqueKind::Distance)
        EXPECT_LE(double(flipped), kMaxStepMismatchFraction * covered);
    else
        EXPECT_EQ(flipped, 0) << "pixels where the CPU twin and the GPU took different step counts";
}

const TwinCase kCases[] = {
    {"flat_bricks_plane", TechniqueKind::Flat, "bricks", MeshKind::Plane, 40, 1},
    {"parallax_bricks_plane", TechniqueKind::Parallax, "bricks", MeshKind::Plane, 40, 1},
    {"parallax_noise_sphere", TechniqueKind::Parallax, "noise", MeshKind::Sphere, 30, 0},
    {"offset_limited_bumps_plane", TechniqueKind::OffsetLimited, "bumps", MeshKind::Plane, 25, 0.5f},
    {"offset_limited_noise_sphere", TechniqueKind::OffsetLimited, "noise", MeshKind::Sphere, 30, 1},
    {"steep_bricks_plane", TechniqueKind::Steep, "bricks", MeshKind::Plane, 35, 1},
    {"steep_noise_sphere", TechniqueKind::Steep, "noise", MeshKind::Sphere, 30, 0},
    {"pom_bricks_plane", TechniqueKind::Pom, "bricks", MeshKind::Plane, 30, 1},
    {"pom_pillars_plane", TechniqueKind::Pom, "pillars", MeshKind::Plane, 20, 1},
    {"pom_noise_sphere", TechniqueKind::Pom, "noise", MeshKind::Sphere, 30, 0.5f},
    {"relief_bumps_plane", TechniqueKind::Relief, "bumps", MeshKind::Plane, 25, 1},
    {"relief_sine_sphere", TechniqueKind::Relief, "sine", MeshKind::Sphere, 30, 0},
    {"secant_pyramids_plane", TechniqueKind::Secant, "pyramids", MeshKind::Plane, 25, 1},
    {"secant_steps_sphere", TechniqueKind::Secant, "steps", MeshKind::Sphere, 30, 1},
    {"cone_bricks_plane", TechniqueKind::Cone, "bricks", MeshKind::Plane, 30, 1},
    {"cone_noise_sphere", TechniqueKind::Cone, "noise", MeshKind::Sphere, 30, 0.5f},
    {"distance_bumps_plane", TechniqueKind::Distance, "bumps", MeshKind::Plane, 25, 1},
    {"distance_pillars_sphere", TechniqueKind::Distance, "pillars", MeshKind::Sphere, 30, 0},
    {"maxmip_pillars_plane", TechniqueKind::Maxmip, "pillars", MeshKind::Plane, 20, 1},
    {"maxmip_noise_sphere", TechniqueKind::Maxmip, "noise", MeshKind::Sphere, 30, 0.5f},
    {"maxmip_noise_plane_wide_repeat", TechniqueKind::Maxmip, "noise", MeshKind::Plane, 25, 1, {72, 20}},
    {"maxmip_bricks_plane_tall_clamp", TechniqueKind::Maxmip, "bricks", MeshKind::Plane, 25, 0.5f, {20, 72},
     Wrap::Clamp},
    // The footprint limits, where the footprint varies (a sphere; a plane seen in perspective).
    {"pom_layers_per_px_noise_sphere", TechniqueKind::Pom, "noise", MeshKind::Sphere, 30, 1, {0, 0}, Wrap::Repeat, 1},
    {"steep_layers_per_px_bricks_plane", TechniqueKind::Steep, "bricks", MeshKind::Plane, 20, 1, {0, 0}, Wrap::Repeat, 2},
    {"relief_layers_per_px_bumps_sphere", TechniqueKind::Relief, "bumps", MeshKind::Sphere, 25, 0.5f, {0, 0}, Wrap::Repeat, 2},
    {"secant_layers_per_px_pyramids_plane", TechniqueKind::Secant, "pyramids", MeshKind::Plane, 25, 1, {0, 0}, Wrap::Repeat, 4},
    {"maxmip_lod_px_noise_sphere", TechniqueKind::Maxmip, "noise", MeshKind::Sphere, 30, 0.5f, {256, 256}, Wrap::Repeat,
     0, 1},
    {"maxmip_lod_px_pillars_plane_clamp", TechniqueKind::Maxmip, "pillars", MeshKind::Plane, 20, 1, {200, 120},
     Wrap::Clamp, 0, 2},
    // Filtered reads where the map is minified (a 256^2 or 200 x 120 map over 96 x 96 pixels: LOD 1 to 3).
    {"pom_filter_reads_noise_sphere", TechniqueKind::Pom, "noise", MeshKind::Sphere, 30, 1, {256, 256}, Wrap::Repeat, 0, 0,
     1},
    {"relief_filter_reads_bricks_plane_clamp", TechniqueKind::Relief, "bricks", MeshKind::Plane, 25, 0.5f, {200, 120},
     Wrap::Clamp, 0, 0, 1},
    {"steep_filter_reads_layers_pillars_plane", TechniqueKind::Steep, "pillars", MeshKind::Plane, 20, 1, {256, 256},
     Wrap::Repeat, 4, 0, 1},
};
INSTANTIATE_TEST_SUITE_P(Techniques, TwinAgreement, testing::ValuesIn(kCases), caseName);

}  // namespace
}  // namespace plab::test
