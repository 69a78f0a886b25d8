// The cheapest technique setting that meets an error budget (`plab tune`; issue 16 asks the editor's
// accuracy panel for the same): every setting of the bench's sweep (benchSweep, from the technique
// table) rendered over a few views of one preset, each pixel's uv against the exact hit, and the
// setting with the fewest texture fetches per pixel (docs/design.md "Steps, fetches, iterations")
// whose worst p99 over the views is within the budget. Fetches, not time: they are the same on
// every machine and do not drift with its load. Needs a current GL context; writes no files.
// TuneSweep is the same sweep one candidate at a time, for a caller that must stay responsive (the
// editor's UI thread): GL steps on the context's thread, the exact hits on any thread.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec2.hpp>

#include "core/error_budget.h"
#include "core/heightmap.h"
#include "core/image.h"
#include "core/preset.h"
#include "gl/renderer.h"
#include "measure/measure.h"

namespace plab {

struct TuneCandidate {
    BenchSetting setting;
    double worstP99 = 0;          // in the budget's unit (texels or px), worst over the views
    double fetches = 0;           // per covered pixel, mean over the views
    double iterations = 0;        // likewise
    double worstCapFraction = 0;  // pixels whose steps reached the technique's cap, worst view
    bool meets = false;           // worstP99 <= the budget
};

struct TuneResult {
    std::vector<float> elevationsDeg;      // the camera elevation of each view
    glm::ivec2 size{0};                    // each view's resolution
    std::vector<TuneCandidate> candidates;  // in sweep order
    int chosen = -1;                        // the cheapest that meets, or -1
    int mostAccurate = -1;                  // the lowest worstP99 (for the message when none meets)
};

// The preset's camera elevation and `bandDeg` either side, clamped to [2, 90] degrees, without
// repeats (a band of 0 is the preset's view alone).
std::vector<float> tuneElevations(float presetElevationDeg, float bandDeg);

// The sweep of tunePreset in steps. Per candidate (in sweep order, for each elevation in turn):
// render() draws it and reads its targets back (GL: the renderer's context must be current),
// exactHits() finds B for every covered pixel where the kept ones do not apply (pure CPU, the
// first candidate of each view only; it may run on another thread while nothing else touches the
// sweep), measure() scores the candidate against them and moves to the next. result() after the
// last is what tunePreset returns: it is tunePreset's own loop, so the choice is the same.
class TuneSweep {
public:
    // `map` and `albedo` must outlive the sweep.
    TuneSweep(const Preset& preset, const HeightMap& map, const Image& albedo, ErrorBudget budget,
              std::vector<float> elevationsDeg, glm::ivec2 size);
    size_t total() const { return mTotal; }  // candidates x elevations
    size_t done() const { return mDone; }
    bool finished() const { return mDone >= mTotal; }

    // The technique settings render() draws next (its structures may be built beforehand, on any
    // thread, into the core's caches: techniqueResources).
    TechniqueSettings nextSettings() const;
    void render(Renderer& renderer);
    bool needsExactHits() const;  // after render(): exactHits() has work
    void exactHits(const WorkControl& control = {});
    void measure();
    TuneResult result() const;  // the choice, once finished()

private:
    Preset mView;
    const HeightMap& mMap;
    const Image& mAlbedo;
    ErrorBudget mBudget;
    TuneResult mResult;
    ExactHitSolver mSolver;
    TechniqueSettings mBase;
    size_t mTotal = 0, mDone = 0;
    std::unique_ptr<ExactHits> mExact;   // the current elevation's (one raster, every candidate)
    std::optional<RenderTargets> mTargets;  // read by render(), scored by measure()
};

// The preset's own view (mesh, camera, wrap, maps) at each elevation, at `size`, unlit (the uv and
// the technique's counts do not depend on the shading). Cheapest: fewest mean fetches, then fewest
// iterations, then sweep order. `progress` (may be empty) is called after each candidate.
TuneResult tunePreset(Renderer& renderer, const Preset& preset, const HeightMap& map, const Image& albedo,
                      ErrorBudget budget, const std::vector<float>& elevationsDeg, glm::ivec2 size,
                      const std::function<void(size_t done, size_t total)>& progress = {});

}  // namespace plab
