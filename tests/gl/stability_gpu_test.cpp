// The stability grid on the GPU (llvmpipe): the same all-pairs cases and bounds table as the CPU
// run (tests/stability_grid.h), each fragment evaluated by the shader through
// Renderer::evaluateCases (the technique with To and E given), and checked by the same function.
// Also: where both meet the bounds, the CPU twin and the GPU agree on every case: the same step
// count and the same uv within the twin tolerance (the one case that differed, maxmip with a tiny
// unnormalised E, came from the twin skipping the shared entry point; it now goes through it).
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "gl_fixture.h"
#include "stability_grid.h"

namespace plab::test {
namespace {
using namespace plab::grid;

TEST(StabilityGridGpu, EveryTechniqueHoldsItsBoundsOnTheGpu) {
    const std::vector<Row> rows = allPairs();
    Renderer& r = glRenderer();
    std::map<int, std::map<std::string, int>> failures;
    int runs = 0, flipped = 0, agreeing = 0;
    for (const TechniqueBound& tb : kBounds) {
        const HeightMap* sceneMap = nullptr;
        Wrap sceneWrap = Wrap::Repeat;
        for (const Row& row : rows) {
            const Case c = makeCase(row, tb.kind);
            Preset p;
            p.technique = c.settings;
            p.wrap = c.wrap;
            p.renderSize = {8, 8};
            if (c.map != sceneMap || c.wrap != sceneWrap) {
                r.setScene(p, *c.map, deriveAlbedo(*c.map));
                sceneMap = c.map;
                sceneWrap = c.wrap;
            } else {
                r.setView(p);
            }
            const auto gpu = r.evaluateCases({c.To}, {c.eye});
            ++runs;
            std::string detail;
            if (const auto failure = checkResult(c, tb, gpu[0].uv, gpu[0].steps, &detail)) {
                ++failures[int(tb.kind)][*failure];
                ADD_FAILURE() << "GPU " << *failure << " (" << detail << ", uv " << gpu[0].uv.x << ", " << gpu[0].uv.y
                              << ", " << gpu[0].steps << " steps): " << describe(c);
                continue;
            }
            const TechniqueResult cpu =
                runTechnique(c.settings, *c.map, c.wrap, c.To, c.eye, techniqueResources(c.settings, *c.map, c.wrap));
            if (cpu.steps != gpu[0].steps || cpu.fetches != gpu[0].fetches) {
                ++flipped;
                ADD_FAILURE() << "CPU " << cpu.steps << " steps " << cpu.fetches << " fetches, GPU " << gpu[0].steps
                              << " steps " << gpu[0].fetches << " fetches: " << describe(c);
            }
            const double e = texelDistance(double(cpu.uv.x) - gpu[0].uv.x, double(cpu.uv.y) - gpu[0].uv.y,
                                           c.map->width(), c.map->height());
            // Twin tolerance (1e-3 texels), plus the float resolution of uv at 65536 tiles.
            const double tol = 1e-3 + roundingAllowance(c.To, 0.0) * std::max(c.map->width(), c.map->height());
            EXPECT_LE(e, tol) << "CPU and GPU disagree: " << describe(c);
            ++agreeing;
        }
    }
    std::printf("[stability-gpu] %zu all-pairs cases x %d techniques = %d GPU runs; %d agree with the CPU twin, "
                "%d took different step counts (a flipped comparison)\n",
                rows.size(), kTechniqueCount, runs, agreeing, flipped);
    for (const auto& [k, f] : failures)
        for (const auto& [kind, n] : f)
            std::printf("[stability-gpu] %s: %s x%d\n", techniqueName(TechniqueKind(k)), kind.c_str(), n);
    EXPECT_EQ(flipped, 0);
}

}  // namespace
}  // namespace plab::test
