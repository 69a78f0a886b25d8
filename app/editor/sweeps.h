// The accuracy panel's two sweeps, run a small unit at a time so the editor's UI thread stays
// live: the GL work (a technique timed and read back, or one setting of plab tune's sweep
// rendered) runs on the UI thread, where the context is, one unit per frame; the exact hits, the
// expensive part (~2.5 us a pixel), and the structures a technique reads (cone map, distance
// volume, pyramid: techniqueResources into the core's caches, which the renderer then finds) run
// on a ui::Worker between them. The results are those of
// the blocking versions: AccuracySweep measures as the panel always has, CheapestSweep is
// measure/tune.h's TuneSweep, tunePreset's own loop. Destroying one cancels and joins its worker.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/preset.h"
#include "gl/renderer.h"
#include "measure/measure.h"
#include "measure/tune.h"
#include "ui/heat_map_job.h"
#include "ui/math_view.h"
#include "ui/worker.h"

namespace plab::editor {

// Every technique at the document's settings over `view` (already at the panel's size, unlit):
// time (glFinish + steady clock, median of kFrames after kWarmup) and every pixel's error against
// B, summarised and put on a Pareto frontier.
class AccuracySweep {
public:
    static constexpr int kWarmup = 1, kFrames = 3;
    AccuracySweep(const Preset& view, std::shared_ptr<const ui::SolverScene> scene, const Image& albedo);
    // One technique timed and read back (GL), or nothing while its exact hits are computed.
    // Throws what the renderer throws.
    void step(Renderer& bench);
    bool waiting() const { return bool(mWorker); }  // for the worker: no GL work to do this frame
    bool finished() const { return mNext >= kTechniqueCount && !mWorker; }
    float fraction() const;      // of the phase in status(): the exact hits, then the techniques
    std::string status() const;  // "exact hits 40%", "cone map 20%", "timing pom (5 of 10)"
    ui::AccuracyReport report();  // once finished (the frontier marked)

private:
    void measure();
    std::set<TechniqueKind> mPrepared;  // techniques whose structures the worker has built
    std::string mWorkerPhase;           // what the worker computes
    Preset mView;
    std::shared_ptr<const ui::SolverScene> mScene;
    Image mAlbedo;
    ExactHits mExact;
    ui::AccuracyReport mReport;
    int mNext = 0;  // the technique to time next
    FrameTiming mTiming;
    RenderTargets mTargets;  // of technique mNext, awaiting its exact hits
    double mFlatMs = 0.0;
    std::unique_ptr<ui::Worker> mWorker;  // last: destroyed (cancelled, joined) first
};

// plab tune's sweep over `view` at `size`, band 0 (the view's own elevation), within `budget`.
class CheapestSweep {
public:
    CheapestSweep(const Preset& view, std::shared_ptr<const ui::SolverScene> scene, const Image& albedo, double budget,
                  glm::ivec2 size);
    // Settings rendered and scored until `sliceMs` have passed (at least one), or until one needs
    // its exact hits, which the worker then computes. Throws what the renderer throws.
    void step(Renderer& bench, double sliceMs);
    bool waiting() const { return bool(mWorker); }
    bool finished() const { return mSweep.finished() && !mWorker; }
    float fraction() const;      // of the phase in status(): the exact hits, then the settings
    std::string status() const;  // "exact hits 40%", "setting 7 of 52"
    TuneResult result() const { return mSweep.result(); }
    glm::ivec2 size() const { return mSize; }
    double budget() const { return mBudget; }

private:
    std::shared_ptr<const ui::SolverScene> mScene;
    Image mAlbedo;
    Wrap mWrap;
    std::vector<TechniqueSettings> mPrepared;  // settings whose structures the worker has built
    std::string mWorkerPhase;                  // what the worker computes
    double mBudget;
    glm::ivec2 mSize;
    TuneSweep mSweep;
    std::unique_ptr<ui::Worker> mWorker;
};

}  // namespace plab::editor
