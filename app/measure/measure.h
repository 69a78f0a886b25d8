// What `plab bench` measures and the editor's accuracy panel measures too (README "plab bench"):
// the sweep of each technique's step settings (from the technique table), frames timed with
// glFinish and a steady clock (GL timer queries are meaningless on llvmpipe), and every pixel's
// uv against the exact hit. Needs a current GL context for the Renderer; writes no files.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/bench_stats.h"
#include "core/exact_hit.h"
#include "core/preset.h"
#include "core/technique_table.h"
#include "core/work_control.h"
#include "gl/renderer.h"

namespace plab {

// [SECTION] sweep ---------------------------------------------------------------------------------
// One point of a technique's cost sweep: its step settings, in the technique's order; the others
// are left at the preset's.
struct BenchSetting {
    TechniqueKind kind = TechniqueKind::Flat;
    SettingValues values;

    std::string key() const { return settingsKey(values); }  // "max_steps=32,min_steps=8"; "" for none
    std::string label() const;                                // "pom max_steps=32,min_steps=8"
    int value(std::string_view key) const;                    // the value it sets for `key`, or -1
    TechniqueSettings apply(TechniqueSettings s) const;
};

// Per technique of the table, the product of its swept step settings (the first outermost) with the
// derived ones (POM's min_steps) set from each point; a technique with none is one point.
std::vector<BenchSetting> benchSweep(bool quick);
// 90, 60, 40, 20, 10, 5 degrees; --quick: 60, 20, 5.
std::vector<float> benchElevations(bool quick);
inline constexpr float kBenchAzimuthDeg = 30.0f;
// The preset's height map, wrap, scale and plane, on a plane seen orthographically at
// `elevationDeg` (azimuth kBenchAzimuthDeg, so E is the same at every pixel), unlit, sized so the
// plane covers the whole image at every elevation.
Preset benchView(const Preset& base, float elevationDeg, glm::ivec2 size);

// [SECTION] frame timing ----------------------------------------------------------------------------
struct FrameTiming {
    double medianMs = 0, iqrMs = 0;
    double ratioToReference = 1;  // median over frame pairs of this frame's time / the reference's
};

// How frames are timed: the wall clock around a frame ended by glFinish on llvmpipe (whose GL timer
// queries measure nothing useful: its work runs on threads the query does not see), a GL_TIME_ELAPSED
// query on any other driver (a GPU's own clock). From the renderer's GL_RENDERER.
enum class FrameClock { Wall, GpuTimer };
FrameClock frameClockOf(const Renderer& r);
const char* frameClockName(FrameClock c);  // "wall", "gpu_timer"

// One frame of the renderer's current view, in milliseconds, by frameClockOf(r).
double frameMs(Renderer& r);

// `frames` frames of `view` after `warmup` ones. With a `reference` (the flat technique on the same
// scene) each frame comes right after a frame of it and the ratio is taken pair by pair: this
// machine's speed drifts by up to 2x over tens of seconds, while a run's own frames agree within
// ~4% IQR. Without one, `view` must already be the renderer's view.
FrameTiming timeFrames(Renderer& r, const Preset& view, const Preset* reference, int warmup, int frames);

// Renders the current view once more with the per-pixel cost counted and reads it back (the
// renderer's counting is switched off again after; timed frames never write the cost target).
RenderTargets countedReadback(Renderer& r);

// [SECTION] accuracy ------------------------------------------------------------------------------
// B for each pixel of one raster, kept across passes over it (every technique of one view sees the
// same To and E): a pixel's B is computed again only where its To differs from the last pass's.
class ExactHits {
public:
    ExactHits(const ExactHitSolver& solver, double heightScale, double referencePlane)
        : mSolver(&solver), mHeightScale(heightScale), mReferencePlane(referencePlane) {}
    const ExactHit& at(glm::ivec2 size, glm::ivec2 pixel, glm::vec2 To, glm::vec3 E);
    // B for every covered pixel of `targets`, as measureAccuracy would ask for them (so it then
    // finds them all kept): the expensive part of a measurement (~2.5 us a pixel), pure CPU, which
    // may run on a worker thread while nothing else touches this object. `control`: cancel
    // (WorkCancelled; the pixels done stay kept) and the fraction of rows done.
    void fill(const RenderTargets& targets, const WorkControl& control = {});
    // Whether fill() would compute any B (the raster differs from the kept one somewhere).
    bool needsFill(const RenderTargets& targets) const;

private:
    struct Pixel {
        glm::vec2 To{NAN};
        ExactHit exact;
    };
    const ExactHitSolver* mSolver;
    double mHeightScale, mReferencePlane;
    glm::ivec2 mSize{0, 0};
    std::vector<Pixel> mPixels;
};

struct PixelError {  // one pixel spelled out, for `plab probe` to reproduce
    glm::ivec2 pixel{0};
    glm::vec2 To{0.0f};
    glm::vec3 E{0.0f};
    glm::dvec2 uv{0.0};
    double errorTexels = 0;
    std::optional<double> errorPx;      // core/screen_error.h; null where the footprint is singular
    int fetches = -1, iterations = -1;  // the technique's counts there (-1: not counted)
    glm::vec4 footprint{0.0f};          // the technique's footprint input there (zero: not counted)
};

// A per-pixel count (fetches or iterations, docs/design.md "Steps, fetches and iterations") over the
// covered pixels.
struct CountSummary {
    bool counted = false;  // false: the frame was rendered without Renderer::setCountCost
    double mean = 0, p99 = 0, max = 0;
    // Each pixel charged its group's slowest (core/bench_stats.h groupMaxMean): 4 x 2 pixels
    // (llvmpipe's 8 lanes) and 8 x 4 (a 32-lane warp). 0 where not measured.
    double groupMax8 = 0, groupMax32 = 0;
};

struct Accuracy {
    ErrorSummary errors;        // over the pixels with a B (core/bench_stats.h)
    PixelErrorSummary errorsPx; // the same in screen pixels (core/screen_error.h)
    long long coveredPixels = 0;
    double capFraction = 0;     // of covered pixels whose steps reached `stepCap` (0: not counted)
    CountSummary fetches, iterations;  // from targets.cost where the frame counted them
    std::vector<PixelError> samples;  // with recordSamples: the pixels (W/2, H/4), (W/2, H/2), (W/5, 3H/4)
};

// Every covered pixel of `targets` (Renderer::readback(true)): its uv against B, in texels of a
// `mapSize` map (docs/design.md "Error of a technique") and in screen pixels through the pixel's
// footprint in targets.uvTo (core/screen_error.h), and its fetches and iterations where the frame
// counted them.
Accuracy measureAccuracy(const RenderTargets& targets, ExactHits& exact, glm::ivec2 mapSize, int stepCap,
                         bool recordSamples = false);

// The same errors split by each pixel's own elevation (asin E.z, degrees): what a perspective view
// (`plab bench --view preset`) reports besides its whole-frame figures. A band holds the pixels
// with lo <= elevation < hi (the bench's: 60-40, 40-20, 20-10, 10-3).
struct ElevationBand {
    double loDeg = 0, hiDeg = 0;
    ErrorSummary errors;
    PixelErrorSummary errorsPx;
};
std::vector<ElevationBand> accuracyByElevation(const RenderTargets& targets, ExactHits& exact, glm::ivec2 mapSize,
                                               const std::vector<std::pair<double, double>>& bandsDeg);

// [SECTION] swim ----------------------------------------------------------------------------------
// Texture swim and flattening (core/swim.h) over a grid of a frame's covered pixels (every
// `stride`-th pixel both ways, from (stride / 2, stride / 2)): at each, the CPU twin and B at the
// pixel's To with its E tilted +-0.5 degree in elevation, in texels and in screen pixels (the
// pixel's footprint) per degree.
struct SwimSummary {
    double swimP50 = 0, swimP99 = 0, flatteningP50 = 0, flatteningP99 = 0;  // texels per degree
    double swimPxP50 = 0, swimPxP99 = 0, flatteningPxP50 = 0, flatteningPxP99 = 0;  // screen px per degree
    long long samples = 0, samplesPx = 0;  // grid pixels with a motion (and a footprint)
};
SwimSummary measureSwim(const RenderTargets& targets, const TechniqueSettings& settings, const HeightMap& map,
                        Wrap wrap, const ExactHitSolver& solver, int stride);

}  // namespace plab
