// `plab tune`'s measuring (measure/tune.h): the bench's sweep over the preset's own views, chosen by
// fetches per pixel under an error budget.
#include "measure/tune.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <utility>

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

TuneSweep::TuneSweep(const Preset& preset, const HeightMap& map, const Image& albedo, ErrorBudget budget,
                     std::vector<float> elevationsDeg, glm::ivec2 size)
    : mView(preset), mMap(map), mAlbedo(albedo), mBudget(budget), mSolver(map, preset.wrap),
      mBase(preset.technique.sanitized()) {
    mResult.elevationsDeg = std::move(elevationsDeg);
    mResult.size = size;
    for (const BenchSetting& s : benchSweep(false)) mResult.candidates.push_back({s});
    mTotal = mResult.elevationsDeg.size() * mResult.candidates.size();
    mView.renderSize = size;
    mView.effects = {};
    mView.normalMap.reset();  // unlit: nothing reads it
}

TechniqueSettings TuneSweep::nextSettings() const {
    if (finished()) return mBase;
    return mResult.candidates[mDone % mResult.candidates.size()].setting.apply(mBase);
}

void TuneSweep::render(Renderer& renderer) {
    if (finished()) return;
    const size_t candidate = mDone % mResult.candidates.size();
    const bool first = candidate == 0;  // of its elevation
    if (first) {
        mView.camera.elevationDeg = mResult.elevationsDeg[mDone / mResult.candidates.size()];
        // The same To per pixel for every setting of this view: B once.
        mExact = std::make_unique<ExactHits>(mSolver, mBase.heightScale, mBase.referencePlane);
    }
    mView.technique = mResult.candidates[candidate].setting.apply(mBase);
    if (first) renderer.setScene(mView, mMap, mAlbedo);
    else renderer.setView(mView);
    mTargets = countedReadback(renderer);
}

bool TuneSweep::needsExactHits() const { return mTargets && mExact->needsFill(*mTargets); }

void TuneSweep::exactHits(const WorkControl& control) {
    if (mTargets) mExact->fill(*mTargets, control);
}

void TuneSweep::measure() {
    if (!mTargets) return;
    TuneCandidate& c = mResult.candidates[mDone % mResult.candidates.size()];
    const double views = double(mResult.elevationsDeg.size());
    const Accuracy a = measureAccuracy(*mTargets, *mExact, {mMap.width(), mMap.height()}, stepCap(mView.technique));
    // A view with no pixel to judge (no B, or every footprint singular) cannot meet any budget.
    const bool px = mBudget.unit == ErrorUnit::Pixels;
    const long long judged = px ? a.errorsPx.pixels : a.errors.pixels;
    const double p99 = judged > 0 ? (px ? a.errorsPx.p99 : a.errors.p99) : std::numeric_limits<double>::infinity();
    c.worstP99 = std::max(c.worstP99, p99);
    c.fetches += a.fetches.mean / views;
    c.iterations += a.iterations.mean / views;
    c.worstCapFraction = std::max(c.worstCapFraction, a.capFraction);
    mTargets.reset();
    ++mDone;
}

TuneResult TuneSweep::result() const {
    TuneResult result = mResult;
    for (size_t i = 0; i < result.candidates.size(); ++i) {
        TuneCandidate& c = result.candidates[i];
        c.meets = c.worstP99 <= mBudget.value;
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

TuneResult tunePreset(Renderer& renderer, const Preset& preset, const HeightMap& map, const Image& albedo,
                      ErrorBudget budget, const std::vector<float>& elevationsDeg, glm::ivec2 size,
                      const std::function<void(size_t, size_t)>& progress) {
    TuneSweep sweep(preset, map, albedo, budget, elevationsDeg, size);
    while (!sweep.finished()) {
        sweep.render(renderer);
        sweep.exactHits();
        sweep.measure();
        if (progress) progress(sweep.done(), sweep.total());
    }
    return sweep.result();
}

}  // namespace plab
