// `plab tune PRESET [--max-error-px PX | --max-error TEXELS] [-o OUT.json] [--band DEG] [--size WxH]`: the cheapest
// technique setting whose p99 error meets the budget over the preset's view and a band of
// elevations around it (measure/tune.h), the table it chose from, and the tuned preset.
#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "cli/common.h"
#include "core/error_budget.h"
#include "core/technique_table.h"
#include "io/preset_io.h"
#include "measure/tune.h"

namespace plab::cli {
namespace {

struct TuneOptions {
    std::string preset, out;
    SizeOption size;
    std::optional<double> maxErrorTexels;  // --max-error
    std::optional<double> maxErrorPx;      // --max-error-px (the default: kDefaultPixelBudget)
    float band = 15.0f;
};

// The preset's render size scaled down so its long side is at most 320 (keeps the aspect).
glm::ivec2 defaultTuneSize(glm::ivec2 renderSize) {
    constexpr int kLongSide = 320;
    const int longSide = std::max(renderSize.x, renderSize.y);
    if (longSide <= kLongSide) return renderSize;
    const double k = double(kLongSide) / double(longSide);
    return {std::max(1, int(std::lround(renderSize.x * k))), std::max(1, int(std::lround(renderSize.y * k)))};
}

int runTune(const TuneOptions& o, const GlobalOptions& global) {
    if (o.maxErrorTexels && o.maxErrorPx) throw UsageError("--max-error and --max-error-px: give one budget, not both");
    const ErrorBudget budget = o.maxErrorTexels ? ErrorBudget{*o.maxErrorTexels, ErrorUnit::Texels}
                               : o.maxErrorPx   ? ErrorBudget{*o.maxErrorPx, ErrorUnit::Pixels}
                                                : kDefaultPixelBudget;
    if (!std::isfinite(budget.value) || budget.value < 0)
        throw UsageError(fmt::format("{} {}: must be a number of {} >= 0",
                                     budget.unit == ErrorUnit::Texels ? "--max-error" : "--max-error-px", budget.value,
                                     errorUnitName(budget.unit)));
    const char* unit = errorUnitName(budget.unit);
    LoadedScene scene = loadScene(o.preset);
    const glm::ivec2 size = !given(o.size) ? defaultTuneSize(scene.preset.renderSize) : sizeOf(o.size);
    const std::vector<float> elevations = tuneElevations(scene.preset.camera.elevationDeg, o.band);
    Headless gl(global);
    const TuneResult r = tunePreset(gl.renderer, scene.preset, scene.heightMap, scene.albedo, budget, elevations, size,
                                    [](size_t done, size_t total) {
                                        fmt::print(stderr, "\rmeasuring {}/{}", done, total);
                                        if (done == total) fmt::print(stderr, "\n");
                                    });
    fmt::print("views: {}x{} px, the preset's camera at elevation {} deg (its {:g} +/- {:g}, within 2..90), unlit\n",
               size.x, size.y, fmt::join(elevations, ", "), scene.preset.camera.elevationDeg, o.band);
    fmt::print("{:<2}{:<15} {:<30} {:>12} {:>12} {:>12} {:>6}\n", "", "technique", "setting", fmt::format("p99 {}", unit), "fetches/px",
               "iter./px", "meets");
    for (size_t i = 0; i < r.candidates.size(); ++i) {
        const TuneCandidate& c = r.candidates[i];
        fmt::print("{:<2}{:<15} {:<30} {:>12.4g} {:>12.1f} {:>12.1f} {:>6}\n", int(i) == r.chosen ? "*" : "",
                   techniqueName(c.setting.kind), c.setting.key().empty() ? "-" : c.setting.key(), c.worstP99,
                   c.fetches, c.iterations, c.meets ? "yes" : "no");
    }
    if (r.chosen < 0) {
        const TuneCandidate& best = r.candidates[size_t(r.mostAccurate)];
        fmt::print(stderr, "plab tune: {}: no setting meets p99 <= {:g} {} over these views; the most accurate is {} "
                           "(p99 {:.4g})\n",
                   o.preset, budget.value, unit, best.setting.label(), best.worstP99);
        return kExitMismatch;
    }
    const TuneCandidate& c = r.candidates[size_t(r.chosen)];
    fmt::print("chose {} : p99 {:.4g} {} (<= {:g}), {:.1f} fetches and {:.1f} iterations per pixel\n",
               c.setting.label(), c.worstP99, unit, budget.value, c.fetches, c.iterations);
    if (!o.out.empty()) {
        Preset tuned = scene.preset;
        tuned.technique = c.setting.apply(scene.preset.technique);
        savePreset(tuned, o.out);
        fmt::print("wrote {}\n", o.out);
    }
    return kExitOk;
}

}  // namespace

void registerTune(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<TuneOptions>();
    CLI::App* sub = app.add_subcommand(
        "tune", "The cheapest technique setting (fewest texture fetches) whose p99 error meets a budget");
    sub->add_option("preset", opts->preset, "Preset JSON file")->required();
    sub->add_option("--max-error-px", opts->maxErrorPx,
                    "Error budget: p99 over every view, in screen pixels (core/screen_error.h; the default, " +
                        describe(kDefaultPixelBudget) + ")");
    sub->add_option("--max-error", opts->maxErrorTexels, "Error budget in texels of the height map instead");
    sub->add_option("-o,--output", opts->out, "Write the preset with the chosen technique and setting here");
    sub->add_option("--band", opts->band,
                    "Also the preset's camera this many degrees lower and higher (default 15; 0: its view alone)");
    addSizeOption(sub, "--size", opts->size, "Resolution of each view (default: the preset's, long side at most 320)");
    sub->callback([opts, &global, &exitCode] { exitCode = runTune(*opts, global); });
}

}  // namespace plab::cli
