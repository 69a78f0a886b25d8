// Accuracy of one technique over a sweep of one step setting, per bench preset and elevation: the
// views, renderer and per-pixel error of `plab bench` (measure/measure.h) without its timing, so a
// single technique can be measured in seconds (plab bench has no technique filter yet). Prints a
// Markdown table of p50, p99 and max error in texels, the share of pixels at the step cap and the
// mean steps per covered pixel, the other settings being the preset's (as in plab bench); --worst N
// lists each run's N worst pixels for `plab probe --uv U,V --eye X,Y,Z`. Measures only; asserts
// nothing.
//   plab_technique_sweep [--technique distance] [--setting distance_steps] [--values 8,16,32,64,128]
//                        [--elevations 60,40] [--size 512] [--set key=value]... [--worst N] [PRESET...]
// Default presets: presets/bench/*.json (run from the source tree).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/exact_hit.h"
#include "core/probe.h"
#include "core/technique_table.h"
#include "gl/renderer.h"
#include "io/scene_io.h"
#include "measure/measure.h"
#include "platform/osmesa_context.h"

namespace {
using namespace plab;

std::vector<double> numbers(const std::string& list) {
    std::vector<double> out;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, ',');) out.push_back(std::atof(item.c_str()));
    return out;
}

int fail(const std::string& what) {
    std::fprintf(stderr, "plab_technique_sweep: %s\n", what.c_str());
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::string technique = "distance", setting = "distance_steps";
    std::vector<double> values = {8, 16, 32, 64, 128}, elevations = {60, 40};
    std::vector<std::pair<std::string, double>> fixed;
    int size = 512, worst = 0;
    std::vector<std::string> presets;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool hasValue = i + 1 < argc;
        if (a == "--technique" && hasValue)
            technique = argv[++i];
        else if (a == "--setting" && hasValue)
            setting = argv[++i];
        else if (a == "--values" && hasValue)
            values = numbers(argv[++i]);
        else if (a == "--elevations" && hasValue)
            elevations = numbers(argv[++i]);
        else if (a == "--size" && hasValue)
            size = std::clamp(std::atoi(argv[++i]), 16, 4096);
        else if (a == "--worst" && hasValue)
            worst = std::max(0, std::atoi(argv[++i]));
        else if (a == "--set" && hasValue) {
            const std::string kv = argv[++i];
            const size_t eq = kv.find('=');
            if (eq == std::string::npos) return fail("--set needs key=value");
            fixed.emplace_back(kv.substr(0, eq), std::atof(kv.c_str() + eq + 1));
        } else if (a.rfind("--", 0) == 0)
            return fail("unknown option " + a);
        else
            presets.push_back(a);
    }
    if (presets.empty())
        for (const auto& e : std::filesystem::directory_iterator("presets/bench"))
            if (e.path().extension() == ".json") presets.push_back(e.path().string());
    std::sort(presets.begin(), presets.end());
    const auto kind = techniqueFromName(technique);
    const SettingInfo* swept = findSetting(setting);
    if (!kind) return fail("unknown technique " + technique);
    if (!swept) return fail("unknown setting " + setting);

    OsmesaContext context;
    Renderer renderer(std::string(PLAB_SOURCE_DIR) + "/shaders");
    std::printf(
        "| preset | elevation | %s | p50 | p99 | max | cap fraction | mean steps |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n",
        setting.c_str());
    for (const std::string& path : presets) {
        const LoadedScene scene = loadScene(path);
        const std::string name = std::filesystem::path(path).stem().string();
        const ExactHitSolver solver(scene.heightMap, scene.preset.wrap);
        TechniqueSettings base = scene.preset.technique;
        base.kind = *kind;
        for (const auto& [key, value] : fixed) {
            const SettingInfo* info = findSetting(key);
            if (!info) return fail("unknown setting " + key);
            info->set(base, value);
        }
        for (double el : elevations) {
            ExactHits exact(solver, base.heightScale, base.referencePlane);
            bool first = true;
            for (double v : values) {
                Preset view = benchView(scene.preset, float(el), {size, size});
                view.technique = base;
                swept->set(view.technique, v);
                if (first)
                    renderer.setScene(view, scene.heightMap, scene.albedo);
                else
                    renderer.setView(view);
                first = false;
                renderer.render(true);
                const RenderTargets t = renderer.readback(true);
                const Accuracy acc = measureAccuracy(
                    t, exact, {scene.heightMap.width(), scene.heightMap.height()}, stepCap(view.technique));
                double steps = 0;
                for (int y = 0; y < size; ++y)
                    for (int x = 0; x < size; ++x)
                        if (!std::isnan(t.uvTo.at(x, y, 0))) steps += t.eyeSteps.at(x, y, 3);
                std::printf("| %s | %.0f | %g | %.3f | %.3f | %.3f | %.4f | %.1f |\n", name.c_str(), el, v,
                            acc.errors.p50, acc.errors.p99, acc.errors.max, acc.capFraction,
                            steps / double(std::max<long long>(acc.coveredPixels, 1)));
                std::fflush(stdout);
                // The `worst` pixels spelled out (to reproduce with `plab probe --uv U,V --eye X,Y,Z`).
                std::vector<std::tuple<double, int, int>> ranked;
                for (int y = 0; y < size && worst > 0; ++y)
                    for (int x = 0; x < size; ++x) {
                        if (std::isnan(t.uvTo.at(x, y, 0))) continue;
                        const glm::vec2 To(t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3));
                        const glm::vec3 E(t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1),
                                          t.eyeSteps.at(x, y, 2));
                        const ExactHit& b = exact.at({size, size}, {x, y}, To, E);
                        if (!b.found()) continue;
                        const glm::dvec2 uv(t.uvTo.at(x, y, 0), t.uvTo.at(x, y, 1));
                        ranked.emplace_back(
                            errorTexels(uv, b.uv, scene.heightMap.width(), scene.heightMap.height()), x, y);
                    }
                std::sort(ranked.rbegin(), ranked.rend());
                for (size_t r = 0; r < std::min(ranked.size(), size_t(worst)); ++r) {
                    const auto [e, x, y] = ranked[r];
                    std::printf(
                        "    pixel %d,%d error %.3f uv %.6f,%.6f to %.6f,%.6f eye %.6f,%.6f,%.6f steps %d\n",
                        x, y, e, t.uvTo.at(x, y, 0), t.uvTo.at(x, y, 1), t.uvTo.at(x, y, 2),
                        t.uvTo.at(x, y, 3), t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1),
                        t.eyeSteps.at(x, y, 2), int(t.eyeSteps.at(x, y, 3)));
                }
            }
        }
    }
    return 0;
}
