// Seeing the math (editor/analysis.h): the probe, the heat maps and the accuracy panel's sweeps,
// moved out of the editor's main class; the editor is reached only through AnalysisHost.
#include "editor/analysis.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/bench_stats.h"
#include "core/cross_section.h"
#include "core/heat_map.h"
#include "core/probe.h"
#include "core/screen_error.h"
#include "core/swim.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "editor/sweeps.h"
#include "gl/renderer.h"
#include "measure/measure.h"
#include "measure/tune.h"
#include "ui/math_view.h"
#include "ui/worker.h"

namespace plab::editor {

namespace {
using Clock = std::chrono::steady_clock;
double msBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

struct Analysis::SwimJob {
    uint64_t frame = 0;
    Image eyeSteps;  // the frame's, for the colours
    SwimField field;
    Clock::time_point start;
    std::unique_ptr<ui::Worker> worker;  // last: cancelled and joined first
};

Analysis::Analysis(AnalysisHost& host) : mHost(host) {}

Analysis::~Analysis() {
    if (mHeatTexture) glDeleteTextures(1, &mHeatTexture);
}

void Analysis::sceneChanged() {
    mExact = std::make_shared<const ui::SolverScene>(mHost.heightMap(), mHost.state().preset.wrap);
    mMesh = makeMesh(mHost.state().preset.mesh);
    mProbedAt.reset();
    mHost.math().heatDirty = true;
}

bool Analysis::active() const { return mHeatJob.active() || mSwimJob || mAccuracySweep || mCheapestSweep; }

bool Analysis::wantsFrame() const {
    return (mAccuracySweep && !mAccuracySweep->waiting()) || (mCheapestSweep && !mCheapestSweep->waiting()) ||
           mHeatJob.wantsRows();
}

// To, E, uv and steps at the probed pixel from the renderer's float targets (attachments 1 and 2,
// one texel each), then the CPU probe of every technique and the cross-section built from it.
void Analysis::updatePixelProbe() {
    ui::MathView& math = mHost.math();
    // The last full-resolution answer stays until the view settles; while a structure is built the
    // CPU twins (every technique, structures included) would build it again here, on the UI thread.
    if (mHost.reducedOnScreen() || mHost.structuresRunning()) return;
    const std::optional<glm::ivec2> pixel = ui::probedPixel(math);
    const glm::ivec2 size = mHost.renderer().framebufferSize();
    if (!pixel || pixel->x >= size.x || pixel->y >= size.y) {
        math.pixel.reset();
        mProbedAt.reset();
        return;
    }
    if (mProbedAt && mProbedAt->first == *pixel && mProbedAt->second == mHost.renderGeneration() &&
        math.pixel && math.pixel->pinned == bool(math.pinned))
        return;
    mProbedAt = std::make_pair(*pixel, mHost.renderGeneration());
    float uvTo[4] = {}, eyeSteps[4] = {};
    glBindFramebuffer(GL_READ_FRAMEBUFFER, mHost.renderer().framebuffer());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    const int glRow = size.y - 1 - pixel->y;  // GL rows count from the bottom
    glNamedFramebufferReadBuffer(mHost.renderer().framebuffer(), GL_COLOR_ATTACHMENT1);
    // The pixel and its neighbours inside the frame: their To gives the footprint (core/screen_error.h)
    // that the twins' footprint limits read.
    const int x0 = std::max(pixel->x - 1, 0), x1 = std::min(pixel->x + 1, size.x - 1);
    const int r0 = std::max(glRow - 1, 0), r1 = std::min(glRow + 1, size.y - 1);
    const int w = x1 - x0 + 1, h = r1 - r0 + 1;
    std::vector<float> rows(size_t(w) * size_t(h) * 4);
    glReadPixels(x0, r0, w, h, GL_RGBA, GL_FLOAT, rows.data());
    Image around(w, h, 4);
    for (int y = 0; y < h; ++y)  // GL's rows bottom-up, the image's top-down
        std::copy_n(&rows[size_t(h - 1 - y) * size_t(w) * 4], size_t(w) * 4, &around.at(0, y, 0));
    const glm::ivec2 at(pixel->x - x0, (r1 - glRow));
    for (int c = 0; c < 4; ++c) uvTo[c] = around.at(at.x, at.y, c);
    glNamedFramebufferReadBuffer(mHost.renderer().framebuffer(), GL_COLOR_ATTACHMENT2);
    glReadPixels(pixel->x, glRow, 1, 1, GL_RGBA, GL_FLOAT, eyeSteps);
    glNamedFramebufferReadBuffer(mHost.renderer().framebuffer(), GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);

    ui::PixelProbe p;
    p.pixel = *pixel;
    p.pinned = bool(math.pinned);
    p.current = mHost.state().preset.technique.kind;
    p.mapWidth = mHost.heightMap().width();
    p.mapHeight = mHost.heightMap().height();
    p.surface = std::isfinite(uvTo[0]) && std::isfinite(uvTo[2]) && std::isfinite(eyeSteps[2]);
    if (p.surface) {
        p.gpuUv = {uvTo[0], uvTo[1]};
        p.To = {uvTo[2], uvTo[3]};
        p.eyeTS = {eyeSteps[0], eyeSteps[1], eyeSteps[2]};
        p.gpuSteps = int(eyeSteps[3]);
        const Preset view = ui::viewPreset(mHost.state());
        const CameraFrame camera = cameraFrame(view.camera, float(size.x) / float(size.y));
        std::optional<glm::vec3> light;
        if (view.light) light = view.light->direction;
        p.frame = ui::fragmentFrame(mMesh, camera, size, *pixel, light);
        std::vector<TechniqueKind> kinds;
        for (int k = 0; k < kTechniqueCount; ++k) kinds.push_back(TechniqueKind(k));
        const std::optional<glm::dmat2> J = footprintAt(around, at.x, at.y);
        p.probe = probeFragment(mHost.state().preset.technique, mExact->solver, p.To, p.eyeTS, kinds,
                                J ? footprintOf(*J) : glm::vec4(0.0f));
        p.section = buildCrossSection(p.probe, mHost.state().preset.technique, mHost.heightMap(), mHost.state().preset.wrap);
    }
    if (mHost.logProbe()) {
        if (!p.surface) {
            fmt::print("probe pixel={},{} viewport={}x{} background\n", pixel->x, pixel->y, size.x, size.y);
        } else {
            const ProbedTechnique& cpu = p.probe.techniques[size_t(p.current)];
            const auto& x = p.section;
            const SectionAnswer& tn = x.answers[size_t(TechniqueKind::Parallax)];
            fmt::print("probe pixel={},{} viewport={}x{} technique={} to={:.7f},{:.7f} eye={:.6f},{:.6f},{:.6f} "
                       "gpu_uv={:.7f},{:.7f} cpu_uv={:.7f},{:.7f} gpu_steps={} cpu_steps={} exact={} "
                       "error_texels={:.4f} signed_error_texels={:+.4f} tn_signed_error_texels={:+.4f} "
                       "section_samples={} profile={}\n",
                       pixel->x, pixel->y, size.x, size.y, techniqueName(p.current), p.To.x, p.To.y, p.eyeTS.x,
                       p.eyeTS.y, p.eyeTS.z, p.gpuUv.x, p.gpuUv.y, cpu.result.uv.x, cpu.result.uv.y, p.gpuSteps,
                       cpu.result.steps, x.exact ? "found" : "none", cpu.errorTexels.value_or(NAN),
                       cpu.signedErrorTexels.value_or(NAN), tn.signedErrorTexels.value_or(NAN),
                       x.answers[size_t(p.current)].samples.size(), x.profile.size());
        }
        std::fflush(stdout);
    }
    math.pixel = std::move(p);
}

// The heat map over the viewport, from a full readback of the float targets, only when the frame
// or the heat map's settings changed. Steps: built here (one pass over the pixels). Error: the exact
// hits are a worker's (ui/heat_map_job.h); the texture starts transparent and takes each band of
// rows as it is done. A new frame cancels the job in flight; the reduced frames drawn while the
// view moves do not start one (full-resolution frames only).
// A whole heat map at once (steps, swim): its texture, and its legend for the panel.
void Analysis::showHeatImage(HeatMapImage image) {
    ui::MathView& math = mHost.math();
    if (mHeatTexture == 0) glCreateTextures(GL_TEXTURE_2D, 1, &mHeatTexture);
    glBindTexture(GL_TEXTURE_2D, mHeatTexture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    // Row 0 of the image is the top: ImGui's uv (0, 0) is the texture's first row, so no flip.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.rgba.width, image.rgba.height, 0, GL_RGBA, GL_FLOAT,
                 image.rgba.pixels.data());
    glBindTexture(GL_TEXTURE_2D, 0);
    math.heatTexture = mHeatTexture;
    image.rgba = Image();
    math.heatLegend = std::move(image);
}

void Analysis::updateHeatMap() {
    ui::MathView& math = mHost.math();
    if (mHeatJob.active() && (math.heatMap != ui::HeatMapView::Error || mHeatJob.frame() != mHost.renderGeneration())) {
        mHeatJob.cancel();  // joins within one sample's walk
        math.heatFraction = 1.0f;
        mHost.logLine(fmt::format("heat map: exact hits cancelled after {:.0f} ms ({} frames): the frame changed",
                        msBetween(mHeatStart, Clock::now()), mHeatFrames));
    }
    if (mSwimJob && (math.heatMap != ui::HeatMapView::Swim || mSwimJob->frame != mHost.renderGeneration())) {
        mSwimJob.reset();  // cancels and joins within one sample
        math.heatFraction = 1.0f;
        mHost.logLine("heat map: swim cancelled: the frame changed");
    }
    if (math.heatMap == ui::HeatMapView::Off || mHost.reducedOnScreen()) return;  // full-resolution frames only
    if (math.heatDirty || mHeatGeneration != mHost.renderGeneration()) {
        math.heatDirty = false;
        mHeatGeneration = mHost.renderGeneration();
        if (math.heatMap == ui::HeatMapView::Error) {
            startHeatMapJob(mHost.renderer().framebufferSize());
        } else if (math.heatMap == ui::HeatMapView::Swim) {
            startSwimJob();
        } else {
            const RenderTargets t = mHost.renderer().readback(true);
            HeatMapOptions options;
            options.alpha = math.heatAlpha;
            options.kind = HeatMapKind::Steps;
            showHeatImage(buildHeatMap(t.eyeSteps, nullptr, options));
            if (mHost.logProbe())
                fmt::print("heatmap steps {}x{} legend={}..{} data_max={:.4f} pixels={} undefined={}\n",
                           t.eyeSteps.width, t.eyeSteps.height, math.heatLegend.legendMin, math.heatLegend.legendMax,
                           math.heatLegend.dataMax, math.heatLegend.pixels, math.heatLegend.undefined);
        }
    }
    if (mHeatJob.active()) takeHeatMapRows();
    if (mSwimJob) takeSwimResult();
}

// Swim needs the twin at two tilts and B at both per sample (~10 us): the whole frame's targets are
// read back once (as the steps map does) and the field is computed on a worker.
void Analysis::startSwimJob() {
    ui::MathView& math = mHost.math();
    const RenderTargets t = mHost.renderer().readback(true);
    auto job = std::make_unique<SwimJob>();
    job->frame = mHost.renderGeneration();
    job->eyeSteps = t.eyeSteps;
    job->start = Clock::now();
    const TechniqueSettings settings = mHost.state().preset.technique.sanitized();
    const Wrap wrap = mHost.state().preset.wrap;
    const int stride = math.swimStride;
    SwimJob* out = job.get();
    job->worker = std::make_unique<ui::Worker>(
        [out, scene = mExact, uvTo = t.uvTo, eyeSteps = t.eyeSteps, settings, wrap, stride](const WorkControl& c) {
            const TechniqueResources res = techniqueResources(settings, scene->map, wrap, c.cancelOnly());
            out->field = swimField(uvTo, eyeSteps, settings, scene->map, wrap, res, scene->solver, stride, c);
        });
    mSwimJob = std::move(job);
    math.heatFraction = 0.0f;
    mHost.logLine(fmt::format("heat map: swim started for frame {} ({}x{}, every {} px)", mHost.renderGeneration(),
                              t.uvTo.width, t.uvTo.height, stride));
}

void Analysis::takeSwimResult() {
    ui::MathView& math = mHost.math();
    if (!mSwimJob->worker->done()) {
        math.heatFraction = mSwimJob->worker->progress();
        return;
    }
    const std::unique_ptr<SwimJob> job = std::move(mSwimJob);
    math.heatFraction = 1.0f;
    if (job->worker->failed() || job->worker->cancelled()) {
        if (job->worker->failed()) {
            mHost.state().statusLine = "swim heat map failed: " + job->worker->error();
            mHost.logLine(mHost.state().statusLine);
        }
        return;
    }
    HeatMapOptions options;
    options.kind = HeatMapKind::SwimPx;
    options.alpha = math.heatAlpha;
    options.legendMax = math.swimLegendMax;
    showHeatImage(buildSwimHeatMap(job->eyeSteps, job->field, options));
    mHost.logLine(fmt::format("heat map: swim {}x{} (every {} px) done in {:.0f} ms", job->field.gridWidth,
                              job->field.gridHeight, job->field.stride, msBetween(job->start, Clock::now())));
    if (mHost.logProbe())
        fmt::print("heatmap swim {}x{} stride={} legend={}..{} data_max={:.4f} pixels={} undefined={} samples={}\n",
                   job->field.width, job->field.height, job->field.stride, math.heatLegend.legendMin,
                   math.heatLegend.legendMax, math.heatLegend.dataMax, math.heatLegend.pixels,
                   math.heatLegend.undefined, job->field.samples);
}

void Analysis::startHeatMapJob(glm::ivec2 size) {
    const Clock::time_point startMs = Clock::now();
    ui::MathView& math = mHost.math();
    const int w = size.x, h = size.y;
    ui::HeatMapRequest r;
    r.scene = mExact;
    r.width = w;
    r.height = h;
    const TechniqueSettings s = mHost.state().preset.technique.sanitized();
    r.heightScale = s.heightScale;
    r.referencePlane = s.referencePlane;
    r.stride = math.errorStride;
    r.options.kind = math.errorInPixels ? HeatMapKind::ErrorPx : HeatMapKind::Error;
    r.options.legendMax = math.errorLegendMax;
    r.options.alpha = math.heatAlpha;
    r.frame = mHost.renderGeneration();
    if (mHeatJob.active())
        mHost.logLine(fmt::format("heat map: exact hits restarted after {:.0f} ms ({} frames): the settings changed",
                        msBetween(mHeatStart, Clock::now()), mHeatFrames));
    mHeatJob.start(std::move(r));
    const double jobMs = msBetween(startMs, Clock::now());
    mHeatStart = Clock::now();
    mHeatFrames = 0;
    mHeatReadMs = 0.0;
    const Clock::time_point texStart = Clock::now();
    math.heatFraction = 0.0f;
    // A transparent texture of the frame's size, filled band by band.
    if (mHeatTexture == 0) glCreateTextures(GL_TEXTURE_2D, 1, &mHeatTexture);
    glBindTexture(GL_TEXTURE_2D, mHeatTexture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
    const float clear[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    glClearTexImage(mHeatTexture, 0, GL_RGBA, GL_FLOAT, clear);
    glBindTexture(GL_TEXTURE_2D, 0);
    math.heatTexture = mHeatTexture;
    mHost.logLine(fmt::format("heat map: exact hits started for frame {} ({}x{}, every {} px; job {:.1f} ms, texture {:.1f} ms)",
                    mHost.renderGeneration(), w, h, math.errorStride, jobMs, msBetween(texStart, Clock::now())));
}

// The rows the worker has finished since the last frame go into the texture; once all are, the
// legend takes the final counts.
void Analysis::takeHeatMapRows() {
    ui::MathView& math = mHost.math();
    ++mHeatFrames;
    if (mHeatJob.wantsRows()) {
        // The frame's targets a band a frame (a whole float target takes ~0.1 s to read back on
        // llvmpipe at 1280x720), sized to take about kHeatReadMs.
        constexpr double kHeatReadMs = 6.0;
        const int begin = mHeatJob.rowsSupplied();
        const int end = std::min(begin + mHeatReadRows, mHeatJob.height());
        const Clock::time_point start = Clock::now();
        const RenderTargets band = mHost.renderer().readbackRayTargets(begin, end);
        const double ms = msBetween(start, Clock::now());
        mHeatJob.supplyRows(band.uvTo, band.eyeSteps);
        mHeatReadMs += ms;
        mHeatReadRows = std::clamp(int(double(end - begin) * kHeatReadMs / std::max(ms, 0.1)), 8, 512);
    }
    const ui::HeatMapJob::Rows rows = mHeatJob.takeRows();
    const ErrorHeatMapBands* bands = mHeatJob.bands();
    if (rows.end > rows.begin && bands) {
        const Image& rgba = bands->image().rgba;
        glBindTexture(GL_TEXTURE_2D, mHeatTexture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, rows.begin, rgba.width, rows.end - rows.begin, GL_RGBA, GL_FLOAT,
                        rgba.pixels.data() + size_t(rows.begin) * size_t(rgba.width) * 4);
        glBindTexture(GL_TEXTURE_2D, 0);
    }
    math.heatFraction = mHeatJob.active() ? mHeatJob.progress() : 1.0f;
    if (!rows.error.empty()) {
        mHost.state().statusLine = "heat map failed: " + rows.error;
        mHost.logLine(mHost.state().statusLine);
        math.heatFraction = 1.0f;
        return;
    }
    if (!rows.finished || !bands) return;
    HeatMapImage legend;
    legend.legendMin = bands->image().legendMin;
    legend.legendMax = bands->image().legendMax;
    legend.dataMax = bands->image().dataMax;
    legend.pixels = bands->image().pixels;
    legend.undefined = bands->image().undefined;
    math.heatLegend = std::move(legend);
    math.heatFraction = 1.0f;
    mHost.logLine(fmt::format("heat map: exact hits {}x{} (every {} px) done in {:.0f} ms, {} frames drawn meanwhile, "
                    "readback {:.0f} ms over them",
                    bands->exact().gridWidth, bands->exact().gridHeight, bands->exact().stride,
                    msBetween(mHeatStart, Clock::now()), mHeatFrames, mHeatReadMs));
    if (mHost.logProbe())
        fmt::print("heatmap error {}x{} legend={}..{} data_max={:.4f} pixels={} undefined={}\n",
                   bands->image().rgba.width, bands->image().rgba.height, math.heatLegend.legendMin,
                   math.heatLegend.legendMax, math.heatLegend.dataMax, math.heatLegend.pixels,
                   math.heatLegend.undefined);
}

// The accuracy panel's sweeps (editor/sweeps.h), one unit a frame. A request (the panel's buttons,
// --run-accuracy, --run-cheapest) replaces the sweep in flight; a change to the document restarts
// it on the new view; Cancel drops it.
void Analysis::updateSweeps() {
    ui::MathView& math = mHost.math();
    mSweepFrame = false;
    if (std::exchange(math.cancelSweepRequested, false) && (mAccuracySweep || mCheapestSweep)) {
        const std::string what = mAccuracySweep ? "accuracy check" : "cheapest setting";
        mAccuracySweep.reset();
        mCheapestSweep.reset();
        mHost.state().statusLine = what + " cancelled";
        mHost.logLine(mHost.state().statusLine);
    }
    if (std::exchange(math.accuracyRequested, false)) startSweep(true);
    if (std::exchange(math.cheapestRequested, false)) startSweep(false);
    if ((mAccuracySweep || mCheapestSweep) && mSweepVersion != mHost.documentVersion()) {
        mHost.logLine(fmt::format("{}: the view changed after {:.0f} ms; restarted on the new view",
                        mAccuracySweep ? "accuracy check" : "cheapest setting", msBetween(mSweepStart, Clock::now())));
        startSweep(bool(mAccuracySweep));
    }
    try {
        if (mAccuracySweep) {
            mSweepFrame = !mAccuracySweep->waiting();
            mAccuracySweep->step(*mBench);
            ++mSweepFrames;
            if (mAccuracySweep->finished()) finishAccuracy();
        } else if (mCheapestSweep) {
            mSweepFrame = !mCheapestSweep->waiting();
            mCheapestSweep->step(*mBench, 8.0);  // a few settings a frame: each is a few ms at 320 px
            ++mSweepFrames;
            if (mCheapestSweep->finished()) finishCheapest();
        }
    } catch (const std::exception& e) {
        if (mAccuracySweep) {
            ui::AccuracyReport report;
            report.note = fmt::format("accuracy check failed: {}", e.what());
            math.accuracy = std::move(report);
        } else {
            math.cheapestNote = fmt::format("cheapest setting failed: {}", e.what());
            mHost.state().statusLine = math.cheapestNote;
            mHost.logLine("cheapest: " + math.cheapestNote);
        }
        mAccuracySweep.reset();
        mCheapestSweep.reset();
    }
    if (mAccuracySweep)
        math.sweepStatus = "accuracy check: " + mAccuracySweep->status();
    else if (mCheapestSweep)
        math.sweepStatus = "cheapest setting: " + mCheapestSweep->status();
    else
        math.sweepStatus.clear();
    math.sweepFraction = mAccuracySweep ? mAccuracySweep->fraction() : mCheapestSweep ? mCheapestSweep->fraction() : 0.0f;
}

// The accuracy panel: this view, unlit, at a quarter of the viewport's size, with every technique
// at the document's settings. The cheapest: plab tune's sweep (measure/tune.h) over this view
// alone (its camera elevation, no band), unlit, long side at most 320 pixels.
void Analysis::startSweep(bool accuracy) {
    mAccuracySweep.reset();  // cancels and joins its worker
    mCheapestSweep.reset();
    if (!mBench) mBench = std::make_unique<Renderer>(mHost.renderer().shaderDir());
    Preset view = ui::viewPreset(mHost.state());
    if (accuracy) {
        view.renderSize = glm::clamp(view.renderSize / 4, glm::ivec2(32), glm::ivec2(480));
        view.effects = {};
        view.normalMap.reset();  // unlit: nothing reads it
        mAccuracySweep = std::make_unique<AccuracySweep>(view, mExact, mHost.albedo());
    } else {
        const glm::ivec2 full = view.renderSize;
        const float shrink = std::min(1.0f, 320.0f / float(std::max(full.x, full.y)));
        const glm::ivec2 size = glm::max(glm::ivec2(glm::round(glm::vec2(full) * shrink)), glm::ivec2(8));
        mCheapestSweep =
            std::make_unique<CheapestSweep>(view, mExact, mHost.albedo(), double(mHost.math().errorBudgetTexels), size);
    }
    mSweepVersion = mHost.documentVersion();
    mSweepStart = Clock::now();
    mSweepFrames = 0;
}

void Analysis::finishAccuracy() {
    ui::MathView& math = mHost.math();
    ui::AccuracyReport report = mAccuracySweep->report();
    mAccuracySweep.reset();
    mHost.logLine(fmt::format("accuracy check: done in {:.0f} ms, {} frames drawn meanwhile", msBetween(mSweepStart, Clock::now()),
                    mSweepFrames));
    if (mHost.logProbe()) {
        for (const ui::AccuracyRow& row : report.rows)
            fmt::print("accuracy {} {} p50={:.4f} p99={:.4f} ms={:.3f} ratio={:.3f} frontier={}\n",
                       techniqueName(row.kind), row.setting, row.errors.p50, row.errors.p99, row.medianMs,
                       row.timeRatio, row.onFrontier ? 1 : 0);
        std::fflush(stdout);
    }
    math.accuracy = std::move(report);
}

// The setting with the fewest fetches per pixel whose p99 meets the budget replaces the document's
// technique undoably (ui::applyTechniqueUndoably; Ctrl+Z). Fetches, not time: the same on every machine.
void Analysis::finishCheapest() {
    ui::MathView& math = mHost.math();
    const TuneResult r = mCheapestSweep->result();
    const glm::ivec2 size = mCheapestSweep->size();
    const double budget = mCheapestSweep->budget();
    mCheapestSweep.reset();
    mHost.logLine(fmt::format("cheapest setting: sweep done in {:.0f} ms, {} frames drawn meanwhile",
                    msBetween(mSweepStart, Clock::now()), mSweepFrames));
    if (r.chosen < 0) {
        const TuneCandidate& best = r.candidates[size_t(r.mostAccurate)];
        math.cheapestNote = fmt::format("No setting meets p99 <= {:g} texels in this view ({}x{}); the most "
                                        "accurate is {} (p99 {:.3g}). Nothing changed.",
                                        budget, size.x, size.y, best.setting.label(), best.worstP99);
    } else {
        const TuneCandidate& c = r.candidates[size_t(r.chosen)];
        const std::string what = fmt::format("cheapest meeting {:g} texels: {}", budget, c.setting.label());
        ui::applyTechniqueUndoably(mHost.state(), c.setting.apply(mHost.state().preset.technique), what);
        math.cheapestNote = fmt::format("Applied {} (p99 {:.3g} texels, {:.1f} fetches/px over this view at "
                                        "{}x{}, of {} settings). Ctrl+Z undoes.",
                                        c.setting.label(), c.worstP99, c.fetches, size.x, size.y,
                                        r.candidates.size());
        ui::Changes changes;
        changes.view = true;
        mHost.applyChanges(changes);
    }
    mHost.state().statusLine = math.cheapestNote;
    mHost.logLine("cheapest: " + math.cheapestNote);
}

// [SECTION] editor: frame ------------------------------------------------------------------------

}  // namespace plab::editor
