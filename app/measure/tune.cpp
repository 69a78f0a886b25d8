// `plab tune`'s measuring (measure/tune.h): the bench's sweep over the preset's own views, chosen by
// fetches per pixel under an error budget.
#include "measure/tune.h"

#include <algorithm>
#include <cmath>

#include "core/exact_hit.h"
#include "core/technique_table.h"

namespace plab {

std::vector<float> tuneElevations(float presetElevationDeg, float bandDeg) {
    std::vector<float> out;
    const float band = std::isfinite(bandDeg) ? std::max(0.0f, bandDeg) : 0.0f;
    for (float e : {presetElevationDeg - band, presetElevationDeg, presetElevationDeg + band}) {
        const float c = std::clamp(std::isfinite(e) ? e : 45.0f, 2.0f, 90.0f);
        if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    }
    return out;
}

TuneResult tunePreset(Renderer& renderer, const Preset& preset, const HeightMap& map, const Image& albedo,
                      double maxErrorTexels, const std::vector<float>& elevationsDeg, glm::ivec2 size,
                      const std::function<void(size_t, size_t)>& progress) {
    TuneResult result;
    result.elevationsDeg = elevationsDeg;
    result.size = size;
    const std::vector<BenchSetting> sweep = benchSweep(false);
    for (const BenchSetting& s : sweep) result.candidates.push_back({s});
    const ExactHitSolver solver(map, preset.wrap);
    const TechniqueSettings base = preset.technique.sanitized();
    const glm::ivec2 mapSize(map.width(), map.height());
    const size_t total = elevationsDeg.size() * sweep.size();
    size_t done = 0;
    for (float elevation : elevationsDeg) {
        Preset view = preset;
        view.camera.elevationDeg = elevation;
        view.renderSize = size;
        view.effects = {};
        view.normalMap.reset();  // unlit: nothing reads it
        ExactHits exact(solver, base.heightScale, base.referencePlane);  // the same To per pixel for every setting
        bool first = true;
        for (TuneCandidate& c : result.candidates) {
            view.technique = c.setting.apply(base);
            if (first) renderer.setScene(view, map, albedo);
            else renderer.setView(view);
            first = false;
            const RenderTargets t = countedReadback(renderer);
            const Accuracy a = measureAccuracy(t, exact, mapSize, stepCap(view.technique));
            c.worstP99 = std::max(c.worstP99, a.errors.p99);
            c.fetches += a.fetches.mean / double(elevationsDeg.size());
            c.iterations += a.iterations.mean / double(elevationsDeg.size());
            c.worstCapFraction = std::max(c.worstCapFraction, a.capFraction);
            if (progress) progress(++done, total);
        }
    }
    for (size_t i = 0; i < result.candidates.size(); ++i) {
        TuneCandidate& c = result.candidates[i];
        c.meets = c.worstP99 <= maxErrorTexels;
        if (result.mostAccurate < 0 || c.worstP99 < result.candidates[size_t(result.mostAccurate)].worstP99)
            result.mostAccurate = int(i);
        if (!c.meets) continue;
        if (result.chosen < 0) {
            result.chosen = int(i);
            continue;
        }
        const TuneCandidate& best = result.candidates[size_t(result.chosen)];
        if (c.fetches < best.fetches || (c.fetches == best.fetches && c.iterations < best.iterations))
            result.chosen = int(i);
    }
    return result;
}

}  // namespace plab
