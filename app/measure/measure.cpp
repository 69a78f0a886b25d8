// The bench's measuring (measure/measure.h): the sweep from the technique table, frame timing and
// the per-pixel error against the exact hit, for `plab bench` (app/cli/cmd_bench.cpp) and the
// editor's accuracy panel (app/editor/editor.cpp).
// [SECTION] sweep   [SECTION] frame timing   [SECTION] accuracy
#include "measure/measure.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/trigonometric.hpp>

#include "core/probe.h"
#include "core/screen_error.h"
#include "core/swim.h"

namespace plab {

// [SECTION] sweep ---------------------------------------------------------------------------------
std::string BenchSetting::label() const { return std::string(techniqueName(kind)) + " " + key(); }

int BenchSetting::value(std::string_view key) const {
    for (const auto& [info, v] : values)
        if (key == info->key) return v;
    return -1;
}

TechniqueSettings BenchSetting::apply(TechniqueSettings s) const {
    s.kind = kind;
    for (const auto& [info, v] : values) info->set(s, v);
    return s;
}

std::vector<BenchSetting> benchSweep(bool quick) {
    std::vector<BenchSetting> out;
    for (const TechniqueInfo& t : techniques()) {
        std::vector<const std::vector<int>*> axes;
        std::vector<const SettingInfo*> swept;
        for (const SettingUse& u : t.settings)
            if (u.setting->role == SettingRole::Steps && !u.derive) {
                axes.push_back(quick ? &u.quickSweep : &u.sweep);
                swept.push_back(u.setting);
            }
        std::vector<size_t> at(axes.size(), 0);
        for (;;) {
            TechniqueSettings point;
            point.kind = t.kind;
            for (size_t a = 0; a < axes.size(); ++a) swept[a]->set(point, (*axes[a])[at[a]]);
            BenchSetting s{t.kind, {}};
            for (const SettingUse& u : t.settings)
                if (u.setting->role == SettingRole::Steps)
                    s.values.emplace_back(u.setting, u.derive ? u.derive(point) : int(u.setting->get(point)));
            out.push_back(std::move(s));
            size_t a = axes.size();  // the next point: the last axis fastest
            while (a > 0 && ++at[a - 1] == axes[a - 1]->size()) at[--a] = 0;
            if (a == 0) break;
        }
    }
    return out;
}

std::vector<float> benchElevations(bool quick) {
    return quick ? std::vector<float>{60, 20, 5} : std::vector<float>{90, 60, 40, 20, 10, 5};
}

Preset benchView(const Preset& base, float elevationDeg, glm::ivec2 size) {
    Preset p = base;
    p.mesh.kind = MeshKind::Plane;
    p.camera.projection = Projection::Orthographic;
    p.camera.azimuthDeg = kBenchAzimuthDeg;
    p.camera.elevationDeg = elevationDeg;
    p.camera.target = glm::vec3(0.0f);
    p.camera.distance = 3.0f;
    p.camera.orthoHeight = 1.3f * std::sin(glm::radians(elevationDeg));
    p.renderSize = size;
    p.effects = {};  // unlit: the bench times the technique, not the shading
    return p;
}

// [SECTION] frame timing ----------------------------------------------------------------------------
FrameClock frameClockOf(const Renderer& r) {
    return r.rendererName().find("llvmpipe") != std::string::npos ? FrameClock::Wall : FrameClock::GpuTimer;
}

const char* frameClockName(FrameClock c) { return c == FrameClock::Wall ? "wall" : "gpu_timer"; }

double frameMs(Renderer& r) {
    if (frameClockOf(r) == FrameClock::GpuTimer) {
        GLuint query = 0;
        glCreateQueries(GL_TIME_ELAPSED, 1, &query);
        glBeginQuery(GL_TIME_ELAPSED, query);
        r.render(true);
        glEndQuery(GL_TIME_ELAPSED);
        GLuint64 ns = 0;
        glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
        glDeleteQueries(1, &query);
        return double(ns) * 1e-6;
    }
    const auto t0 = std::chrono::steady_clock::now();
    r.render(true);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

FrameTiming timeFrames(Renderer& r, const Preset& view, const Preset* reference, int warmup, int frames) {
    auto frame = [&](const Preset& p) {
        if (reference) r.setView(p);  // alternating; otherwise `view` is already set
        return frameMs(r);
    };
    for (int k = 0; k < warmup; ++k) {
        if (reference) frame(*reference);
        frame(view);
    }
    std::vector<double> ms, ratios;
    for (int k = 0; k < frames; ++k) {
        const double ref = reference ? frame(*reference) : 0.0;
        const double t = frame(view);
        ms.push_back(t);
        if (reference && ref > 0.0) ratios.push_back(t / ref);
    }
    FrameTiming t;
    t.medianMs = percentile(ms, 0.5);
    t.iqrMs = percentile(ms, 0.75) - percentile(ms, 0.25);
    if (!ratios.empty()) t.ratioToReference = percentile(ratios, 0.5);
    return t;
}

RenderTargets countedReadback(Renderer& r) {
    r.setCountCost(true);
    r.render(true);
    RenderTargets t = r.readback(true);
    r.setCountCost(false);
    return t;
}

// [SECTION] accuracy ------------------------------------------------------------------------------
namespace {
// `grid`: a count per pixel, row-major over the frame (glm::ivec2 size), NaN where not covered.
CountSummary summarizeCounts(bool counted, const std::vector<double>& grid, glm::ivec2 size) {
    CountSummary c;
    c.counted = counted;
    std::vector<double> values;
    for (double v : grid)
        if (!std::isnan(v)) values.push_back(v);
    if (!counted || values.empty()) return c;
    c.groupMax8 = groupMaxMean(grid, size.x, size.y, 4, 2);
    c.groupMax32 = groupMaxMean(grid, size.x, size.y, 8, 4);
    double sum = 0;
    for (double v : values) sum += v;
    c.mean = sum / double(values.size());
    c.p99 = percentile(values, 0.99);
    c.max = values.back();  // percentile sorted them
    return c;
}
}  // namespace

const ExactHit& ExactHits::at(glm::ivec2 size, glm::ivec2 pixel, glm::vec2 To, glm::vec3 E) {
    if (size != mSize) {
        mSize = size;
        mPixels.assign(size_t(size.x) * size_t(size.y), Pixel{});
    }
    Pixel& p = mPixels[size_t(pixel.y) * size_t(size.x) + size_t(pixel.x)];
    if (p.To != To) {  // the same raster every pass; recomputed only if not
        p.To = To;
        p.exact = mSolver->intersect(glm::dvec2(To), glm::dvec3(E), mHeightScale, mReferencePlane);
    }
    return p.exact;
}

void ExactHits::fill(const RenderTargets& t, const WorkControl& control) {
    const glm::ivec2 size(t.uvTo.width, t.uvTo.height);
    for (int y = 0; y < size.y; ++y) {
        control.throwIfCancelled();
        control.report(double(y) / double(std::max(size.y, 1)));
        for (int x = 0; x < size.x; ++x) {
            if (!t.covered(x, y)) continue;
            at(size, {x, y}, {t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3)},
               {t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1), t.eyeSteps.at(x, y, 2)});
        }
    }
    control.report(1.0);
}

bool ExactHits::needsFill(const RenderTargets& t) const {
    const glm::ivec2 size(t.uvTo.width, t.uvTo.height);
    if (size != mSize) return true;
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x)
            if (t.covered(x, y) &&
                mPixels[size_t(y) * size_t(size.x) + size_t(x)].To != glm::vec2(t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3)))
                return true;
    return false;
}

std::vector<ElevationBand> accuracyByElevation(const RenderTargets& t, ExactHits& exact, glm::ivec2 mapSize,
                                               const std::vector<std::pair<double, double>>& bandsDeg) {
    const size_t n = bandsDeg.size();
    std::vector<std::vector<double>> errors(n), signedErrors(n), px(n);
    std::vector<long long> undefinedB(n, 0), undefinedPx(n, 0);
    const glm::ivec2 size(t.uvTo.width, t.uvTo.height);
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
            if (!t.covered(x, y)) continue;
            const glm::vec3 E(t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1), t.eyeSteps.at(x, y, 2));
            const double len = glm::length(glm::dvec3(E));
            if (!(len > 0.0)) continue;
            const double el = glm::degrees(std::asin(std::clamp(double(E.z) / len, -1.0, 1.0)));
            size_t band = n;
            for (size_t k = 0; k < n; ++k) {
                const double lo = std::min(bandsDeg[k].first, bandsDeg[k].second);
                const double hi = std::max(bandsDeg[k].first, bandsDeg[k].second);
                if (el >= lo && el < hi) band = k;
            }
            if (band == n) continue;
            const glm::vec2 To(t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3));
            const ExactHit& b = exact.at(size, {x, y}, To, E);
            if (!b.found()) {
                ++undefinedB[band];
                continue;
            }
            const glm::dvec2 uv(t.uvTo.at(x, y, 0), t.uvTo.at(x, y, 1));
            errors[band].push_back(errorTexels(uv, b.uv, mapSize.x, mapSize.y));
            signedErrors[band].push_back(signedErrorTexels(uv, b.uv, glm::dvec3(E), mapSize.x, mapSize.y));
            std::optional<double> e;
            if (const std::optional<glm::dmat2> J = footprintAt(t.uvTo, x, y)) e = errorPixels(*J, uv - b.uv);
            if (e) px[band].push_back(*e);
            else ++undefinedPx[band];
        }
    std::vector<ElevationBand> out(n);
    for (size_t k = 0; k < n; ++k) {
        out[k].loDeg = bandsDeg[k].first;
        out[k].hiDeg = bandsDeg[k].second;
        out[k].errors = summarizeErrors(std::move(errors[k]), signedErrors[k], undefinedB[k]);
        out[k].errorsPx = summarizePixelErrors(std::move(px[k]), undefinedPx[k]);
    }
    return out;
}

SwimSummary measureSwim(const RenderTargets& t, const TechniqueSettings& settings, const HeightMap& map, Wrap wrap,
                        const ExactHitSolver& solver, int stride) {
    SwimSummary out;
    stride = std::max(stride, 1);
    const TechniqueResources resources = techniqueResources(settings, map, wrap);
    std::vector<double> swim, flat, swimPx, flatPx;
    for (int y = stride / 2; y < t.uvTo.height; y += stride)
        for (int x = stride / 2; x < t.uvTo.width; x += stride) {
            if (!t.covered(x, y)) continue;
            const glm::vec2 To(t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3));
            const glm::vec3 E(t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1), t.eyeSteps.at(x, y, 2));
            // The technique's footprint input: the GPU's where the frame counted it, else J's.
            const std::optional<glm::dmat2> J = footprintAt(t.uvTo, x, y);
            const glm::vec4 footprint = !t.footprint.pixels.empty() ? t.techniqueFootprint(x, y)
                                                                    : (J ? footprintOf(*J) : glm::vec4(0.0f));
            const std::optional<ViewMotion> m = viewMotion(settings, map, wrap, resources, solver, To, E, 0.5, footprint);
            if (!m) continue;
            const SwimSplit st = swimTexels(*m, map.width(), map.height());
            swim.push_back(st.swim);
            flat.push_back(st.flattening);
            if (J)
                if (const std::optional<SwimSplit> sp = swimPixels(*m, *J)) {
                    swimPx.push_back(sp->swim);
                    flatPx.push_back(sp->flattening);
                }
        }
    out.samples = (long long)swim.size();
    out.samplesPx = (long long)swimPx.size();
    out.swimP50 = percentile(swim, 0.5);
    out.swimP99 = percentile(swim, 0.99);
    out.flatteningP50 = percentile(flat, 0.5);
    out.flatteningP99 = percentile(flat, 0.99);
    out.swimPxP50 = percentile(swimPx, 0.5);
    out.swimPxP99 = percentile(swimPx, 0.99);
    out.flatteningPxP50 = percentile(flatPx, 0.5);
    out.flatteningPxP99 = percentile(flatPx, 0.99);
    return out;
}

Accuracy measureAccuracy(const RenderTargets& t, ExactHits& exact, glm::ivec2 mapSize, int stepCap,
                         bool recordSamples) {
    Accuracy a;
    const glm::ivec2 size(t.uvTo.width, t.uvTo.height);
    std::vector<double> errors, signedErrors, errorsPx;
    long long undefinedPx = 0;
    const bool counted = t.cost.width == size.x && t.cost.height == size.y;
    // For the group figures (CountSummary), in GL's row order: the targets are read back top row
    // first, while quads and llvmpipe's tiles start at GL's (0, 0), the bottom-left corner.
    std::vector<double> fetchGrid, iterationGrid;
    if (counted) {
        fetchGrid.assign(size_t(size.x) * size_t(size.y), NAN);
        iterationGrid = fetchGrid;
    }
    long long undefinedPixels = 0, capped = 0;
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
            if (!t.covered(x, y)) continue;
            ++a.coveredPixels;
            capped += stepCap > 0 && int(t.eyeSteps.at(x, y, 3)) >= stepCap;
            const glm::vec2 To(t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3));
            const glm::vec3 E(t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1), t.eyeSteps.at(x, y, 2));
            if (counted) {
                const size_t g = size_t(size.y - 1 - y) * size_t(size.x) + size_t(x);
                fetchGrid[g] = double(t.cost.at(x, y, 0));
                iterationGrid[g] = double(t.cost.at(x, y, 1));
            }
            const ExactHit& b = exact.at(size, {x, y}, To, E);
            if (!b.found()) {
                ++undefinedPixels;
                continue;
            }
            const glm::dvec2 uv(t.uvTo.at(x, y, 0), t.uvTo.at(x, y, 1));
            const double e = errorTexels(uv, b.uv, mapSize.x, mapSize.y);
            errors.push_back(e);
            signedErrors.push_back(signedErrorTexels(uv, b.uv, glm::dvec3(E), mapSize.x, mapSize.y));
            std::optional<double> px;
            if (const std::optional<glm::dmat2> J = footprintAt(t.uvTo, x, y)) px = errorPixels(*J, uv - b.uv);
            if (px) errorsPx.push_back(*px);
            else ++undefinedPx;
            if (recordSamples &&
                ((x == size.x / 2 && (y == size.y / 4 || y == size.y / 2)) || (x == size.x / 5 && y == 3 * size.y / 4)))
                a.samples.push_back({{x, y}, To, E, uv, e, px, counted ? int(t.cost.at(x, y, 0)) : -1,
                                     counted ? int(t.cost.at(x, y, 1)) : -1, t.techniqueFootprint(x, y)});
        }
    a.errors = summarizeErrors(std::move(errors), signedErrors, undefinedPixels);
    a.errorsPx = summarizePixelErrors(std::move(errorsPx), undefinedPx);
    a.capFraction = a.coveredPixels ? double(capped) / double(a.coveredPixels) : 0.0;
    a.fetches = summarizeCounts(counted, fetchGrid, size);
    a.iterations = summarizeCounts(counted, iterationGrid, size);
    return a;
}

}  // namespace plab
