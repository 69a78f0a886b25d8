// Cost of each effect (core/effects.h), measured side by side in one process: the same scene with
// and without the effect, frames alternating (so drift and turbo hit both alike), each frame ended
// by glFinish and timed with a steady clock (GL timer queries are meaningless on llvmpipe).
// Prints the median frame time of each and their ratio. Measures only; asserts nothing.
//   plab_effects_bench [--frames N] [--size PIXELS]     (default 15 pairs at 512x512)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/generators.h"
#include "core/variant.h"
#include "gl/renderer.h"
#include "platform/osmesa_context.h"

namespace {
using namespace plab;

struct Pair {
    const char* effect;
    std::vector<std::string> without, with;
    Wrap wrap = Wrap::Repeat;
    float uvScale = 2.0f;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : (v[v.size() / 2] + v[(v.size() - 1) / 2]) / 2.0;
}

double frameMs(Renderer& r) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(true);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    int frames = 15, size = 512;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--frames")) frames = std::max(1, std::atoi(argv[i + 1]));
        if (!std::strcmp(argv[i], "--size")) size = std::clamp(std::atoi(argv[i + 1]), 16, 4096);
    }
    OsmesaContext context;
    Renderer renderer(std::string(PLAB_SOURCE_DIR) + "/shaders");
    // POM (8..32 layers) on 256^2 bricks, a plane at 35 degrees filling most of the frame, a low
    // light so shadows are marched for real.
    Preset base;
    base.technique.kind = TechniqueKind::Pom;
    base.technique.heightScale = 0.06f;
    base.technique.minSteps = 8;
    base.technique.maxSteps = 32;
    base.heightMap.generator.name = "bricks";
    base.heightMap.generator.width = base.heightMap.generator.height = 256;
    base.camera.elevationDeg = 35.0f;
    base.camera.distance = 2.0f;
    base.renderSize = {size, size};
    base.light = Light{};
    base.light->direction = {-0.6f, 0.3f, 0.4f};
    const HeightMap map = generateHeightMap(base.heightMap.generator);
    const Image albedo = deriveAlbedo(map);

    const std::vector<Pair> pairs = {
        {"lighting", {}, {"lighting"}},
        {"self_shadow", {"lighting"}, {"lighting", "self_shadow"}},
        {"silhouette_clip", {"lighting"}, {"lighting", "silhouette_clip"}, Wrap::Clamp, 1.0f},
        {"depth_offset", {"lighting"}, {"lighting", "depth_offset"}},
        {"lod_fade (uv x8)", {"lighting"}, {"lighting", "lod_fade"}, Wrap::Repeat, 8.0f},
        {"debug_steps", {}, {"debug_steps"}},
        {"debug_uv", {}, {"debug_uv"}},
    };
    std::printf("renderer: %s, %dx%d, pom 8-32 layers on bricks, %d alternating frame pairs\n",
                context.renderer().c_str(), size, size, frames);
    std::printf("%-18s %12s %12s %8s\n", "effect", "without ms", "with ms", "ratio");
    for (const Pair& pair : pairs) {
        Preset without = base, with = base;
        without.wrap = with.wrap = pair.wrap;
        without.mesh.uvScale = with.mesh.uvScale = glm::vec2(pair.uvScale);
        without.effects = pair.without;
        with.effects = pair.with;
        renderer.setScene(without, map, albedo);
        renderer.setView(with);  // build both programs before timing
        std::vector<double> a, b;
        for (int i = -2; i < frames; ++i) {  // two warm-up pairs
            renderer.setView(without);
            const double ta = frameMs(renderer);
            renderer.setView(with);
            const double tb = frameMs(renderer);
            if (i >= 0) a.push_back(ta), b.push_back(tb);
        }
        const double ma = median(a), mb = median(b);
        std::printf("%-18s %12.2f %12.2f %8.3f\n", pair.effect, ma, mb, ma > 0.0 ? mb / ma : 0.0);
    }
    return 0;
}
