// The accuracy panel's sweeps in small units (editor/sweeps.h).
#include "editor/sweeps.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "core/bench_stats.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "ui/structure_job.h"

namespace plab::editor {

namespace {
// The technique's step settings as `plab bench` names them (core/technique_table.h), "-" for none.
std::string settingKey(const TechniqueSettings& t) {
    const std::string key = settingsKey(stepSettings(t));
    return key.empty() ? "-" : key;
}

// A worker that has ended: rethrows its failure on the UI thread; false while it runs.
bool workerEnded(std::unique_ptr<ui::Worker>& worker) {
    if (!worker || !worker->done()) return false;
    const std::string error = worker->failed() ? worker->error() : std::string();
    worker.reset();
    if (!error.empty()) throw std::runtime_error("exact hits: " + error);
    return true;
}
}  // namespace

// [SECTION] accuracy ------------------------------------------------------------------------------
AccuracySweep::AccuracySweep(const Preset& view, std::shared_ptr<const ui::SolverScene> scene, const Image& albedo)
    : mView(view), mScene(std::move(scene)), mAlbedo(albedo),
      mExact(mScene->solver, view.technique.sanitized().heightScale, view.technique.sanitized().referencePlane) {
    mReport.size = view.renderSize;
    mReport.frames = kFrames;
}

void AccuracySweep::step(Renderer& bench) {
    if (mWorker) {
        // Ended: the technique's exact hits (then it is measured) or its structures (then timed next).
        if (workerEnded(mWorker) && mTargets.uvTo.width > 0) measure();
        return;
    }
    if (mNext >= kTechniqueCount) return;
    mView.technique.kind = TechniqueKind(mNext);
    if (needsResources(mView.technique.kind) && mPrepared.insert(mView.technique.kind).second) {
        // Its structures first, on the worker (a cone map can take a second): this frame has no GL.
        mWorkerPhase = ui::structureName(mView.technique);
        mWorker = std::make_unique<ui::Worker>(
            [scene = mScene, settings = mView.technique, wrap = mView.wrap](const WorkControl& control) {
                techniqueResources(settings, scene->map, wrap, control);
            });
        return;
    }
    if (mNext == 0) bench.setScene(mView, mScene->map, mAlbedo);
    bench.setView(mView);
    mTiming = timeFrames(bench, mView, nullptr, kWarmup, kFrames);
    mTargets = bench.readback(true);
    if (!mExact.needsFill(mTargets)) {  // every technique after the first: B is kept
        measure();
        return;
    }
    // The first technique: B for every pixel (the same for all), on the worker; nothing else
    // touches mExact or mTargets until it has ended.
    mWorkerPhase = "exact hits";
    mWorker = std::make_unique<ui::Worker>([this](const WorkControl& control) { mExact.fill(mTargets, control); });
}

void AccuracySweep::measure() {
    const Accuracy accuracy = measureAccuracy(mTargets, mExact, {mScene->map.width(), mScene->map.height()}, 0);
    ui::AccuracyRow row;
    row.kind = TechniqueKind(mNext);
    row.setting = settingKey(mView.technique.sanitized());
    row.errors = accuracy.errors;
    row.errorsPx = accuracy.errorsPx;
    row.medianMs = mTiming.medianMs;
    if (mNext == 0) mFlatMs = row.medianMs;
    row.timeRatio = mFlatMs > 0.0 ? row.medianMs / mFlatMs : 0.0;
    mReport.rows.push_back(std::move(row));
    mTargets = RenderTargets();
    ++mNext;
}

float AccuracySweep::fraction() const {
    return mWorker ? mWorker->progress() : float(mNext) / float(kTechniqueCount);
}

std::string AccuracySweep::status() const {
    if (mWorker) return fmt::format("{} {:.0f}%", mWorkerPhase, 100.0f * mWorker->progress());
    if (mNext >= kTechniqueCount) return "done";
    return fmt::format("timing {} ({} of {})", techniqueName(TechniqueKind(mNext)), mNext + 1, kTechniqueCount);
}

ui::AccuracyReport AccuracySweep::report() {
    std::vector<FrontierCandidate> candidates;
    for (const ui::AccuracyRow& row : mReport.rows)
        candidates.push_back({techniqueName(row.kind), row.setting, row.errors.p99, row.timeRatio});
    for (const FrontierCandidate& f : paretoFrontier(candidates))
        for (ui::AccuracyRow& row : mReport.rows)
            if (f.technique == techniqueName(row.kind)) row.onFrontier = true;
    return mReport;
}

// [SECTION] cheapest ------------------------------------------------------------------------------
CheapestSweep::CheapestSweep(const Preset& view, std::shared_ptr<const ui::SolverScene> scene, const Image& albedo,
                             double budget, glm::ivec2 size)
    : mScene(std::move(scene)), mAlbedo(albedo), mWrap(view.wrap), mBudget(budget), mSize(size),
      mSweep(view, mScene->map, mAlbedo, budget, tuneElevations(view.camera.elevationDeg, 0.0f), size) {}

void CheapestSweep::step(Renderer& bench, double sliceMs) {
    using Clock = std::chrono::steady_clock;
    if (mWorker) {
        if (!workerEnded(mWorker)) return;
        mSweep.measure();  // no-op after a structures worker: nothing was read back
    }
    const Clock::time_point start = Clock::now();
    while (!mSweep.finished()) {
        const TechniqueSettings next = mSweep.nextSettings().sanitized();
        // The structures depend on the kind, the distance layers and the height scale, not the steps.
        const auto same = [&](const TechniqueSettings& s) {
            return s.kind == next.kind && s.distanceLayers == next.distanceLayers && s.heightScale == next.heightScale;
        };
        if (needsResources(next.kind) && std::none_of(mPrepared.begin(), mPrepared.end(), same)) {
            mPrepared.push_back(next);
            mWorkerPhase = ui::structureName(next);
            mWorker = std::make_unique<ui::Worker>(
                [scene = mScene, next, wrap = mWrap](const WorkControl& control) {
                    techniqueResources(next, scene->map, wrap, control);
                });
            return;
        }
        mSweep.render(bench);
        if (mSweep.needsExactHits()) {  // the first setting of the view: B on the worker
            mWorkerPhase = "exact hits";
            mWorker = std::make_unique<ui::Worker>([this](const WorkControl& control) { mSweep.exactHits(control); });
            return;
        }
        mSweep.measure();
        if (std::chrono::duration<double, std::milli>(Clock::now() - start).count() >= sliceMs) return;
    }
}

float CheapestSweep::fraction() const {
    return mWorker ? mWorker->progress() : float(mSweep.done()) / float(std::max<size_t>(mSweep.total(), 1));
}

std::string CheapestSweep::status() const {
    if (mWorker) return fmt::format("{} {:.0f}%", mWorkerPhase, 100.0f * mWorker->progress());
    return fmt::format("setting {} of {}", mSweep.done() + 1, mSweep.total());
}

}  // namespace plab::editor
