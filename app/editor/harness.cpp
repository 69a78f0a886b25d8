// The editor's scripted harness (editor/harness.h).
#include "editor/harness.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "gl/renderer.h"
#include "io/preset_io.h"
#include "ui/random_edits.h"
#include "ui/shader_editor.h"
#include "ui/variants_panel.h"

namespace plab::editor {

namespace {
long residentKb() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
    return 0;
}
}  // namespace

long long nonFiniteValues(const RenderTargets& t) {
    long long bad = 0;
    for (float v : t.color.pixels) bad += !(v >= 0.0f && v <= 1.0f);
    for (float v : t.depth.pixels) bad += !(v >= 0.0f && v <= 1.0f);
    const bool counted = t.cost.width == t.uvTo.width && t.cost.height == t.uvTo.height && t.cost.channels >= 2;
    for (int y = 0; y < t.uvTo.height; ++y)
        for (int x = 0; x < t.uvTo.width; ++x) {
            if (!t.covered(x, y)) continue;  // background
            for (int c = 0; c < 4; ++c)
                bad += !std::isfinite(t.uvTo.at(x, y, c)) + !std::isfinite(t.eyeSteps.at(x, y, c));
            bad += !(t.eyeSteps.at(x, y, 3) >= 0.0f);
            if (counted)
                for (int c = 0; c < 2; ++c) bad += !(t.cost.at(x, y, c) >= 0.0f && std::isfinite(t.cost.at(x, y, c)));
        }
    return bad;
}



void runShaderScript(HarnessHost& host, const EditorOptions& options) {
    ui::ShaderEditor& shader = host.shaderEditor();
    if (!options.appendShaderLine.empty()) {
        const int line = shader.doc.appendLine(options.appendShaderLine);
        host.logLine(fmt::format("shader editor: appended line {} to {} ({})", line,
                                 ui::shaderLabel(shader.doc.path(), shader.shaderDir),
                                 shader.doc.dirty() ? "unsaved" : "saved"));
    }
    if (options.saveShader) shader.save();
    host.logShaderEditorEvents();
    if (!options.toggleEffects.empty()) {  // as the Variants panel's checkboxes do
        std::stringstream names(options.toggleEffects);
        for (std::string name; std::getline(names, name, ',');)
            if (!ui::setEffectRequested(host.state().preset, name, !ui::effectRequested(host.state().preset, name)))
                throw OptionError(fmt::format("--toggle-effect {}: not an effect or debug view", name));
        ui::Changes changes;
        changes.view = true;
        host.applyChanges(changes);
    }
}

int runRandomEdits(HarnessHost& host, const EditorOptions& options) {
    constexpr int kRandomEditBatch = 20;
    host.renderer().setCountCost(true);
    ui::RandomEditor random(options.randomEditSeed);
    long long nonFinite = 0;
    int frames = 0;
    long rssFirst = 0, rssMiddle = 0, rssLast = 0;
    std::string firstBad;
    const int batches = (options.randomEdits + kRandomEditBatch - 1) / kRandomEditBatch;
    for (int done = 0; done < options.randomEdits && !host.stopRequested();) {
        for (int k = 0; k < kRandomEditBatch && done < options.randomEdits; ++k, ++done)
            host.applyChanges(random.apply(host.state()));
        host.pollEvents();
        host.drawOneFrame();
        if (options.undoAll) host.drawOneFrame();  // a frame with no change: the batch is a step
        ++frames;
        const long long bad = nonFiniteValues(host.renderer().readback(true));
        if (bad > 0 && firstBad.empty())
            firstBad = fmt::format(" first after edit {} ({})", done, random.lastEdit());
        nonFinite += bad;
        const long rss = residentKb();
        if (frames == 1) rssFirst = rss;
        if (frames == (batches + 1) / 2) rssMiddle = rss;
        rssLast = rss;
    }
    fmt::print("random edits {} frames {} non_finite {}{} rss_kb first {} middle {} last {}\n", options.randomEdits,
               frames, nonFinite, firstBad, rssFirst, rssMiddle, rssLast);
    std::fflush(stdout);
    bool undoOk = true;
    if (options.undoAll) {
        // Every step back (as Ctrl+Z does: ui::undoLast, then what it changed through the
        // renderer and a frame), then every step forward again.
        const std::string edited = presetToJson(host.state().preset, host.state().presetPath);
        const auto walk = [&](bool undo) {
            int steps = 0;
            for (ui::Changes c; undo ? ui::undoLast(host.state(), &c) : ui::redoLast(host.state(), &c); c = {}) {
                host.applyChanges(c);
                host.drawOneFrame();
                nonFinite += nonFiniteValues(host.renderer().readback(true));
                ++steps;
            }
            return steps;
        };
        const int undone = walk(true);
        const bool opened = presetToJson(host.state().preset, host.state().presetPath) == host.state().savedJson;
        const bool clean = !host.state().dirty;
        const int redone = walk(false);
        const bool back = presetToJson(host.state().preset, host.state().presetPath) == edited;
        undoOk = opened && clean && back && undone == redone && undone > 0;
        fmt::print("undo all: undone {} opened {} dirty {} redone {} edited {} non_finite {}\n", undone, int(opened),
                   int(!clean), redone, int(back), nonFinite);
        std::fflush(stdout);
    }
    return nonFinite > 0 || !undoOk ? kEditorFailure : 0;
}


std::string FrameStatistics::summary(const Context& c) const {
    if (mFrameMs.size() <= 2) return "";
    std::vector<double> frameMs(mFrameMs.begin() + 2, mFrameMs.end());  // start-up: first scene, first upload
    std::sort(frameMs.begin(), frameMs.end());
    // draw_max_ms: the longest frame's own work over every frame after those two, the ones drawn
    // while the view settles and the work in flight ends included.
    const std::vector<double> drawMs(mDrawMs.begin() + std::min<ptrdiff_t>(2, ptrdiff_t(mDrawMs.size())), mDrawMs.end());
    const double drawMax = drawMs.empty() ? 0.0 : *std::max_element(drawMs.begin(), drawMs.end());
    return fmt::format("frames {} median_ms={:.2f} p90_ms={:.2f} max_ms={:.2f} viewport {}x{} budget_ms={:g} "
                       "reduced_frames={} min_scale={:.2f} drawn={} median_scale={:.2f} draw_max_ms={:.2f}",
                       frameMs.size(), frameMs[frameMs.size() / 2], frameMs[frameMs.size() * 9 / 10], frameMs.back(),
                       c.viewportW, c.viewportH, c.budgetMs, c.reducedFrames, c.minScale, c.drawn, c.medianScale,
                       drawMax);
}

}  // namespace plab::editor
