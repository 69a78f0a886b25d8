// The live editor (editor/editor.h): the GLFW window, Dear ImGui's backends, the renderer's frame
// blitted into the viewport, and the main loop that wires the parts: the document
// (editor/document.h), hot reload (shader_reload.h), seeing the math (analysis.h), the scene's
// frames (scene_frames.h) and the scripted harness (harness.h). GL work happens only here.
// [SECTION] helpers   [SECTION] the Editor class   [SECTION] editor: set-up   [SECTION] editor: hot reload
// [SECTION] editor: seeing the math   [SECTION] editor: frame   [SECTION] editor: loop
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "editor/editor.h"

#include "editor/analysis.h"
#include "editor/document.h"
#include "editor/harness.h"
#include "editor/scene_frames.h"
#include "editor/shader_reload.h"
#include "editor/sweeps.h"

#include "gl/renderer.h"
#include "io/scene_io.h"
#include "measure/measure.h"
#include "measure/tune.h"
#include "platform/osmesa_context.h"
#include "core/bench_stats.h"
#include "core/camera.h"
#include "core/frame_budget.h"
#include "core/cross_section.h"
#include "core/heat_map.h"
#include "core/probe.h"
#include "core/technique_table.h"
#include "gl/shader_source.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/preset_io.h"
#include "platform/file_watcher.h"
#include "platform/glfw_window.h"
#include "platform/thread_priority.h"
#include "ui/editor_state.h"
#include "ui/heat_map_job.h"
#include "ui/panels.h"
#include "ui/variants_panel.h"

namespace plab::editor {

// [SECTION] helpers ------------------------------------------------------------------------------
namespace {

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}



volatile std::sig_atomic_t gSignalled = 0;
extern "C" void onQuitSignal(int) { gSignalled = 1; }


// ImGui context and backends for one window; torn down before the window goes.
struct ImGuiSession {
    explicit ImGuiSession(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's directory
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init("#version 450");
    }
    ~ImGuiSession() {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    ImGuiSession(const ImGuiSession&) = delete;
    ImGuiSession& operator=(const ImGuiSession&) = delete;
};

// [SECTION] the Editor class ---------------------------------------------------------------------
class Editor : public DocumentHost, public ReloadHost, public HarnessHost, public AnalysisHost {
public:
    Editor(const EditorOptions& options, LoadedScene scene);
    int run();  // the loop, then the layout saved when it changed

private:
    int loop();
    void loadLayout();
    void saveLayout();
    // DocumentHost (editor/document.h): the renderer's side of the document.
    void uploadScene(const Preset& view, const HeightMap& heightMap, const Image& albedo,
                     const Image& normalMap) override {
        mRenderer.setScene(view, heightMap, albedo, normalMap);
    }
    void uploadView(const Preset& view) override { mRenderer.setView(view); }
    TechniqueKind drawnTechnique() const override { return mRenderer.variant().technique; }
    void sceneChanged() override;
    void buildFailed(const std::exception& e) override { noteBuildFailure(e); }
    void redraw() override { mSceneStale = true; }
    void titleChanged(const std::string& title) override { mWindow.setTitle(title); }
    void applyChanges(const ui::Changes& changes) override { mDocument.applyChanges(changes); }
    // ReloadHost (editor/shader_reload.h): what hot reload reads and shows.
    Renderer& renderer() override { return mRenderer; }
    Preset drawnView() override { return mDocument.drawableView(false); }
    Preset documentView() override { return ui::viewPreset(mState); }
    float interactiveScale() const override { return mFrames.governor().interactiveScale(); }
    uint64_t sceneGeneration() const override { return mDocument.sceneGeneration(); }
    bool sceneDrawn() const override { return mRenderGeneration > 0; }
    void logLine(const std::string& line) override { log(line); }
    void statusLine(const std::string& text) override { mState.statusLine = text; }
    void showShaderStatus(bool ok, const std::vector<ui::LogMessage>& messages, const std::string& status) override;
    void newProgram() override { mPanels.math.frames.reset(); }
    void watchedFilesChanged(const std::vector<std::string>& files) override { mPanels.shaderEditor.files = files; }
    // HarnessHost (editor/harness.h): what the scripted harness drives.
    ui::EditorState& state() override { return mState; }
    ui::ShaderEditor& shaderEditor() override { return mPanels.shaderEditor; }
    void drawOneFrame() override { drawFrame(std::string()); }
    bool stopRequested() const override { return gSignalled != 0; }
    void pollEvents() override { GlfwWindow::waitEvents(0.0); }
    // AnalysisHost (editor/analysis.h): what seeing the math reads.
    ui::MathView& math() override { return mPanels.math; }
    const HeightMap& heightMap() const override { return mDocument.heightMap(); }
    const Image& albedo() const override { return mDocument.albedo(); }
    bool logProbe() const override { return mOptions.logProbe; }
    bool structuresRunning() const override { return mDocument.structuresRunning(); }
    uint64_t renderGeneration() const override { return mRenderGeneration; }
    uint64_t documentVersion() const override { return mDocument.version(); }
    void noteBuildFailure(const std::exception& e);
    void handleRequests(bool& quit);
    void drawFrame(const std::string& capturePath, bool fullResolution = false);
    void renderScene(bool fullResolution);
    bool reducedOnScreen() const override { return mFrames.reducedOnScreen(); }
    void writeScreenshot(const std::string& path);
    bool jobsActive() const { return mDocument.structuresRunning() || mAnalysis.active(); }
    // GL work for the next frame: a sweep's unit, or the heat map's next band of targets to read
    // back (else the work in flight waits for its worker, or there is none).
    bool workWantsFrame() const { return mAnalysis.wantsFrame(); }
    void log(const std::string& line) const;
    void logShaderEditorEvents() override;
    void noteVariant();
    glm::ivec2 framebufferSize() const {
        const GlfwWindow::Size s = mWindow.framebufferSize();
        return {s.width, s.height};
    }

    EditorOptions mOptions;
    GlfwWindow mWindow;
    ImGuiSession mImGui;
    Renderer mRenderer;

    ui::EditorState mState;
    ui::PanelState mPanels;
    ui::ShortcutKeys mKeys;
    bool mSceneStale = true;  // the renderer's framebuffer must be drawn again

    uint64_t mRenderGeneration = 0;  // bumped by every render of the scene
    // The panes' layout file (ui/layout.h): where, its text as read (or the defaults'), and whether
    // it may be written (not when it was there but could not be read).
    std::optional<std::string> mLayoutPath;
    std::string mLayoutJson;
    bool mLayoutWritable = true;
    TechniqueSettings mStatsTechnique;  // frame stats reset when it changes

    // Reduced-resolution frames while interacting (core/frame_budget.h): a frame that changes the
    // view, scene or program renders at the governor's scale, upscaled into the viewport; once
    // nothing changed for kDefaultSettleMs the full-resolution frame (plab render's picture) follows.
    SceneFrames mFrames;  // the scene at the governor's scale, then full resolution (editor/scene_frames.h)
    bool mSpinning = false;             // --spin: this frame turns the camera
    std::optional<uint32_t> mLoggedVariant;  // the variant key last logged

    Analysis mAnalysis{*this};  // seeing the math (editor/analysis.h)
    // The preset and its maps, open and save, structures, history (editor/document.h).
    Document mDocument{*this, [] { GlfwWindow::postEmptyEvent(); }};
    std::unique_ptr<ShaderReload> mReload;  // hot reload (editor/shader_reload.h)
};

// [SECTION] editor: set-up -----------------------------------------------------------------------
Editor::Editor(const EditorOptions& options, LoadedScene scene)
    : mOptions(options),
      mWindow("plab", options.windowSize.x, options.windowSize.y),
      mImGui(mWindow.handle()),
      mRenderer(findShaderDir(options.shaders)) {
    ui::Worker::setThreadStart([] { lowerThisThreadPriority(); });  // workers yield to the frames
    mKeys = {GLFW_KEY_F5, GLFW_KEY_R, GLFW_KEY_F12, GLFW_KEY_HOME, GLFW_KEY_S, GLFW_KEY_O, GLFW_KEY_Q, GLFW_KEY_Z,
             GLFW_KEY_Y};
    mState.presetPath = scene.preset.path;
    mDocument.adopt(std::move(scene));
    ReloadOptions reload;
    reload.frameLimitSeconds = options.frameLimitSeconds;
    reload.warm = options.trial == EditorOptions::Trial::Warm;
    reload.watchPolling = options.watchPolling;
    reload.wake = [] { GlfwWindow::postEmptyEvent(); };
    mReload = std::make_unique<ShaderReload>(*this, std::move(reload));
    const std::vector<std::string>& watched = mReload->watchedFiles();
    loadLayout();  // before --show, which opens panes on top of the remembered ones
    if (options.pinPixel) mPanels.math.pinned = *options.pinPixel;
    const std::vector<std::string> unknown = ui::applyShowList(mPanels.math, options.show);
    if (!unknown.empty())
        throw OptionError(fmt::format("--show {}: unknown panel (known: {})", unknown.front(), ui::panelNameList()));
    mPanels.math.accuracyRequested = options.runAccuracy;
    mPanels.math.cheapestRequested = options.runCheapest;
    mPanels.math.errorBudgetTexels = float(options.errorBudgetTexels);
    mPanels.math.frameBudgetMs = float(kFrameBudgetRange.clamp(options.frameBudgetMs, kDefaultFrameBudgetMs));

    ui::ShaderEditor& shader = mPanels.shaderEditor;
    shader.files = watched;
    shader.shaderDir = mRenderer.shaderDir();
    shader.saveKey = GLFW_KEY_S;
    if (!options.editShader.empty()) {
        const std::string file = ui::matchShaderFile(options.editShader, watched, shader.shaderDir);
        if (file.empty()) {
            std::string known;
            for (const auto& f : watched) known += (known.empty() ? "" : ", ") + ui::shaderLabel(f, shader.shaderDir);
            throw OptionError(fmt::format("--edit-shader {}: not a file of the current shader variant ({})",
                                         options.editShader, known));
        }
        if (!shader.openFile(file)) throw OptionError(fmt::format("--edit-shader {}: cannot read it", file));
        mPanels.math.showShaderEditor = true;
    } else if (!options.appendShaderLine.empty() || options.saveShader) {
        throw OptionError("--append-shader-line and --save-shader need --edit-shader FILE");
    }
}

// The panes as they were left. A file that cannot be read is named in one line and left as it is:
// this run keeps the default layout and does not save over it.
void Editor::loadLayout() {
    mLayoutPath = ui::layoutFilePath();
    std::error_code ec;
    if (mLayoutPath && std::filesystem::exists(*mLayoutPath, ec)) {
        try {
            std::ifstream in(*mLayoutPath, std::ios::binary);
            std::ostringstream text;
            text << in.rdbuf();
            if (!in) throw ui::LayoutError(*mLayoutPath + ": cannot read it");
            ui::layoutFromJson(text.str(), *mLayoutPath, mPanels.layout, mPanels.math);
            log("layout read " + *mLayoutPath);
        } catch (const ui::LayoutError& e) {
            mLayoutWritable = false;
            fmt::print(stderr, "plab edit: {} (the default layout is used; the file is left as it is)\n", e.what());
        }
    }
    mLayoutJson = ui::layoutToJson(mPanels.layout, mPanels.math);
}

// Written (atomically, io/atomic_file.h) only when the layout differs from the one read.
void Editor::saveLayout() {
    const std::string json = ui::layoutToJson(mPanels.layout, mPanels.math);
    if (!mLayoutPath || !mLayoutWritable || json == mLayoutJson) return;
    try {
        writeFileAtomically(*mLayoutPath, json, AtomicWriteOptions{.createParents = true});
        mLayoutJson = json;
        log("layout saved " + *mLayoutPath);
    } catch (const WriteError& e) {
        fmt::print(stderr, "plab edit: {} (the layout is not saved)\n", e.what());
    }
}

void Editor::logShaderEditorEvents() {
    for (const std::string& e : mPanels.shaderEditor.takeEvents()) {
        log("shader editor: " + e);
        mState.statusLine = "shader editor: " + e;
    }
}

// The variant the renderer draws, for the Variants panel; logged when it changes.
void Editor::noteVariant() {
    mState.rendererVariantKey = mRenderer.variant().key();
    mState.rendererMapSize = mRenderer.heightMapSize();
    if (mLoggedVariant == mState.rendererVariantKey) return;
    mLoggedVariant = mState.rendererVariantKey;
    log("variant " + ui::variantSummary(mRenderer.variant(), mRenderer.effects()));
}

void Editor::log(const std::string& line) const {
    if (!mOptions.logReloads) return;
    fmt::print("{}\n", line);
    std::fflush(stdout);
}

// [SECTION] editor: hot reload -------------------------------------------------------------------
void Editor::noteBuildFailure(const std::exception& e) {
    mState.shaders.ok = false;
    const auto* build = dynamic_cast<const ShaderBuildError*>(&e);
    mState.shaders.messages = build ? toLog(build->messages)
                                    : std::vector<ui::LogMessage>{{"", 0, "error", e.what()}};
    ++mState.shaders.failures;
    mPanels.shaderEditor.setMessages(mState.shaders.messages);
}

// [SECTION] editor: hot reload's host ------------------------------------------------------------
void Editor::showShaderStatus(bool ok, const std::vector<ui::LogMessage>& messages, const std::string& status) {
    mState.shaders.ok = ok;
    mState.shaders.messages = messages;
    ok ? ++mState.shaders.reloads : ++mState.shaders.failures;
    mPanels.shaderEditor.setMessages(mState.shaders.messages);
    mSceneStale = true;
    mState.statusLine = status;
}

// [SECTION] editor: seeing the math --------------------------------------------------------------
// The exact-hit solver and the mesh follow the document's height map, wrap and mesh.
void Editor::sceneChanged() {
    mAnalysis.sceneChanged();
    mPanels.math.frames.reset();
    mFrames.governor().reset();  // a new scene's cost is learnt from its own frames
}

// [SECTION] editor: frame ------------------------------------------------------------------------
// The scene: at the governor's scale when this frame changed it, at full resolution when asked (a
// screenshot) or once nothing changed for the settle time after a reduced frame; else the frame on
// screen stays. Timed with glFinish and a steady clock (llvmpipe has no meaningful timer queries).
void Editor::renderScene(bool fullResolution) {
    SceneFrames::Request request;
    request.stale = mSceneStale;
    request.fullResolution = fullResolution;
    request.fullSize = ui::viewPreset(mState).renderSize;
    request.pin = mReload->pin();
    std::string settledLine;
    if (!mFrames.render(mRenderer, request, &settledLine)) return;
    if (!settledLine.empty()) log(settledLine);
    mSceneStale = false;
    ++mRenderGeneration;
}

void Editor::drawFrame(const std::string& capturePath, bool fullResolution) {
    const Clock::time_point frameStart = Clock::now();
    mDocument.noteFrame();
    const bool reloadShot = mReload->resultPending() && mOptions.frames == 0 && !mOptions.screenshot.empty();
    fullResolution = fullResolution || !capturePath.empty() || reloadShot;  // screenshots are settled frames
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const glm::ivec2 oldViewport = mState.viewportSize;
    noteVariant();
    ui::Changes changes = ui::drawEditor(mState, mPanels);
    changes |= ui::applyShortcuts(mState, mPanels, mKeys);
    if (mState.viewportSize != oldViewport) changes.view = true;
    mFrames.governor().setBudgetMs(mPanels.math.frameBudgetMs);
    if (mSpinning) {
        ui::orbitCamera(mState.preset.camera, {-float(mState.viewportSize.x) / 360.0f, 0.0f}, mState.viewportSize);
        changes.view = true;
    }
    applyChanges(changes);
    // A slider, a text field or a viewport drag held is one step, committed when it is let go.
    mDocument.observe(ImGui::IsAnyItemActive() || mPanels.dragButton >= 0);
    const TechniqueSettings technique = mState.preset.technique.sanitized();
    if (changes.maps || changes.scene || technique != mStatsTechnique) {
        mPanels.math.frames.reset();  // a parameter changed: new stats
        mStatsTechnique = technique;
    }

    // The scene is drawn before the math panels, which read its targets at the probed pixel.
    renderScene(fullResolution);
    mPanels.math.resolutionScale = mFrames.drawnScale();
    mPanels.math.renderSize = mRenderer.framebufferSize();
    mAnalysis.updatePixelProbe();
    mAnalysis.updateHeatMap();
    mAnalysis.updateSweeps();
    // A sweep's frame says nothing about the scene's cost: the governor does not learn from it.
    const bool sweep = mAnalysis.sweepFrame();
    if (std::exchange(mPanels.math.undoRequested, false)) mDocument.undo();
    ui::drawMathPanels(mState, mPanels);
    logShaderEditorEvents();
    noteVariant();
    ImGui::Render();
    const glm::ivec2 fb = framebufferSize();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb.x, fb.y);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.06f, 0.06f, 0.07f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const glm::ivec2 src = mRenderer.framebufferSize();
    // A reduced frame is stretched over the viewport (bilinear); a full one is copied pixel for pixel.
    const glm::ivec2 dst = reducedOnScreen() ? ui::viewPreset(mState).renderSize : src;
    const glm::ivec2 pos = mState.viewportPos;
    glNamedFramebufferReadBuffer(mRenderer.framebuffer(), GL_COLOR_ATTACHMENT0);
    // Window rows count from the bottom; the viewport's position from the top.
    glBlitNamedFramebuffer(mRenderer.framebuffer(), 0, 0, 0, src.x, src.y, pos.x, fb.y - pos.y - dst.y,
                           pos.x + dst.x, fb.y - pos.y, GL_COLOR_BUFFER_BIT,
                           reducedOnScreen() ? GL_LINEAR : GL_NEAREST);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!capturePath.empty())
        writeScreenshot(capturePath);
    else if (reloadShot)
        writeScreenshot(mOptions.screenshot);  // live runs: the first frame after each reload
    mWindow.swapBuffers();
    glFinish();  // the frame's GPU work counts (llvmpipe: no meaningful timer queries)
    const double frameMs = msBetween(frameStart, Clock::now());
    mFrames.noteFrame(frameMs, sweep);
    if (mPanels.math.showStats) mPanels.math.frames.add(frameMs);

    if (mReload->resultPending()) {
        glFinish();  // "drawn" = the frame with the new program has been executed
        for (const std::string& line : mReload->finishResult(Clock::now())) log(line);
    }
}

// The whole window as drawn (scene and panels), from the back buffer before it is swapped.
void Editor::writeScreenshot(const std::string& path) {
    const glm::ivec2 fb = framebufferSize();
    std::vector<float> rows(size_t(fb.x) * size_t(fb.y) * 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, fb.x, fb.y, GL_RGB, GL_FLOAT, rows.data());
    Image image(fb.x, fb.y, 3);
    const size_t stride = size_t(fb.x) * 3;
    for (int y = 0; y < fb.y; ++y)
        std::copy_n(rows.begin() + ptrdiff_t(size_t(fb.y - 1 - y) * stride), stride,
                    image.pixels.begin() + ptrdiff_t(size_t(y) * stride));
    try {
        writePng8(image, path);
        mState.statusLine = "screenshot " + path;
        log(fmt::format("screenshot {} {}x{} viewport {},{} {}x{}", path, fb.x, fb.y, mState.viewportPos.x,
                        mState.viewportPos.y, mState.viewportSize.x, mState.viewportSize.y));
        const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
        for (const ui::PaneInfo& p : ui::kPaneTable)
            if (const auto& b = mPanels.boxes.panes[size_t(p.pane)])
                log(fmt::format("pane {} {},{} {}x{}", p.name, std::lround(b->x * scale.x), std::lround(b->y * scale.y),
                                std::lround(b->w * scale.x), std::lround(b->h * scale.y)));
    } catch (const std::exception& e) {
        mState.statusLine = fmt::format("screenshot failed: {}", e.what());
        fmt::print(stderr, "plab edit: {}\n", mState.statusLine);
    }
}

// [SECTION] editor: loop -------------------------------------------------------------------------
void Editor::handleRequests(bool& quit) {
    ui::Requests r = std::exchange(mState.requests, {});
    const bool scripted = mOptions.frames > 0 || mOptions.idleTestSeconds > 0.0;
    if (r.reload) mReload->reload({});
    if (r.open) mDocument.open(*r.open);
    if (r.textureSet) mDocument.openTextureSet(*r.textureSet);
    if (r.saveAs) mDocument.save(*r.saveAs);
    if (r.save) {
        if (mState.presetPath.empty()) {
            mPanels.saveAsOpen = true;
            r.quitNow = false;  // nothing saved yet: stay
        } else if (!mDocument.save(mState.presetPath)) {
            r.quitNow = false;
        }
    }
    if (r.quitNow) quit = true;
    if (r.quit) {
        if ((mState.dirty || mPanels.shaderEditor.doc.dirty()) && !scripted)
            mState.showQuitDialog = true;
        else
            quit = true;
    }
    if (r.screenshot) {
        const std::time_t now = std::time(nullptr);
        char stamp[32];
        std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
        drawFrame(fmt::format("plab-{}.png", stamp), true);
    }
}

int Editor::run() {
    const int status = loop();
    saveLayout();
    return status;
}

int Editor::loop() {
    constexpr int kFramesAfterEvent = 3;  // ImGui settles hover and popups within a few frames
    int framesToDraw = kFramesAfterEvent;
    int framesDrawn = 0;
    uint64_t seenEvents = mWindow.eventCount();
    bool quit = false;
    bool ready = false;
    std::optional<Clock::time_point> idleStart;
    int idleFrames = 0;
    FrameStatistics stats;  // scripted runs: wall time per frame and each frame's own work (editor/harness.h)
    Clock::time_point frameStart = Clock::now();
    while (!quit) {
        const bool scripted = mOptions.frames > 0;
        // --frames N --spin: the camera turns in the first N frames; then the view settles.
        mSpinning = mOptions.spin && (!scripted || framesDrawn < mOptions.frames);
        // A reduced frame on screen: wake when the view has settled, for the full-resolution one.
        double settleWait = 1e9;
        if (const auto wait = mFrames.settleWait(Clock::now())) {
            settleWait = *wait;
            if (settleWait == 0.0) framesToDraw = std::max(framesToDraw, 1);
        }
        // A trial in flight is polled often; the last good program keeps drawing meanwhile.
        // Scripted runs past their N frames wait for the settled view and for the work in flight
        // (structures, heat map, sweeps). Work in flight: a sweep with GL work for the next frame
        // draws at once; a worker's progress is drawn every 50 ms (a structure's end posts an event).
        const bool settling = scripted && framesDrawn >= mOptions.frames && (reducedOnScreen() || jobsActive());
        if (jobsActive()) {
            const double jobWait =
                workWantsFrame() ? 0.0 : std::max(0.0, 0.05 - msBetween(frameStart, Clock::now()) / 1000.0);
            settleWait = std::min(settleWait, jobWait);
            if (jobWait == 0.0) framesToDraw = std::max(framesToDraw, 1);
        }
        GlfwWindow::waitEvents(settling                          ? settleWait
                               : scripted || framesToDraw > 0    ? 0.0
                                                                 : std::min(settleWait, !mReload->trialPending() ? 0.25
                                                                                 : mReload->warmTrial() ? 0.002 : 0.02));
        if (gSignalled) break;
        if (mWindow.eventCount() != seenEvents) {
            seenEvents = mWindow.eventCount();
            framesToDraw = kFramesAfterEvent;
        }
        if (auto changes = mReload->takeChanges(); !changes.empty()) {
            // The editor's buffer first: it follows the disk, or keeps unsaved edits and asks.
            for (const FileChange& c : changes)
                if (c.path == mPanels.shaderEditor.doc.path()) mPanels.shaderEditor.onDiskChanged();
            mReload->reload(changes);
            framesToDraw = std::max(framesToDraw, 1);
        }
        if (mReload->poll()) framesToDraw = std::max(framesToDraw, 1);
        mReload->prepare();
        if (mDocument.pollStructures()) framesToDraw = std::max(framesToDraw, 1);
        if (auto dropped = mWindow.takeDroppedPaths(); !dropped.empty()) {
            mDocument.openDropped(dropped);
            framesToDraw = kFramesAfterEvent;
        }
        if (mWindow.closeRequested()) {
            mWindow.clearCloseRequest();
            mState.requests.quit = true;
            framesToDraw = kFramesAfterEvent;
        }
        if (scripted || framesToDraw > 0) {
            // The last scripted frame shows the settled view: after the spin frames, at full resolution
            // (frames go on while a reduced one is on screen; a screenshot frame is never reduced).
            // Likewise after the structures the document's technique reads are built.
            bool last = scripted && framesDrawn + 1 >= mOptions.frames && !mSpinning && !reducedOnScreen() &&
                        !jobsActive();
            const Clock::time_point drawStart = Clock::now();
            drawFrame(last ? mOptions.screenshot : std::string());
            if (scripted) stats.addDraw(msBetween(drawStart, Clock::now()));
            last = last && !reducedOnScreen();
            ++framesDrawn;
            if (idleStart) ++idleFrames;
            framesToDraw = std::max(framesToDraw - 1, 0);
            handleRequests(quit);
            if (last) {
                quit = true;
                if (!mOptions.saveAs.empty() && !mDocument.save(mOptions.saveAs)) {
                    fmt::print(stderr, "plab edit: {}\n", mState.statusLine);
                    return kEditorFailure;
                }
            }
            if (scripted && framesDrawn <= mOptions.frames) stats.addFrame(msBetween(frameStart, Clock::now()));
            frameStart = Clock::now();
            if (!ready) {
                ready = true;
                log(fmt::format("editor ready: pid={} watching {} files ({})", ::getpid(), mReload->watchedFiles().size(),
                                mReload->watcherPolling() ? "polling" : "inotify"));
                runShaderScript(*this, mOptions);
                if (mOptions.randomEdits > 0) return runRandomEdits(*this, mOptions);
                framesToDraw = std::max(framesToDraw, 1);
            }
        }
        if (mOptions.idleTestSeconds > 0.0) {
            if (!idleStart && framesToDraw == 0) idleStart = Clock::now();
            if (idleStart && Clock::now() - *idleStart >= std::chrono::duration<double>(mOptions.idleTestSeconds)) {
                fmt::print("frames drawn: {}\n", idleFrames);
                break;
            }
        }
    }
    const std::string summary =
        stats.summary({mState.viewportSize.x, mState.viewportSize.y, mFrames.governor().budgetMs(),
                       mFrames.reducedFrames(), mFrames.minScale(), framesDrawn, mFrames.medianScale()});
    if (!summary.empty()) log(summary);
    return 0;
}

}  // namespace

int runEditor(const EditorOptions& options) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland)) {
        fmt::print(stderr, "plab edit: no display (DISPLAY is unset); use `plab render PRESET -o OUT.png`\n");
        return kEditorFailure;
    }
    LoadedScene scene = loadScene(options.preset);
    std::unique_ptr<Editor> editor;
    try {
        editor = std::make_unique<Editor>(options, std::move(scene));
    } catch (const ContextError& e) {
        fmt::print(stderr, "plab edit: {}\n", e.what());
        return kEditorFailure;
    }
    struct sigaction action {};
    action.sa_handler = onQuitSignal;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return editor->run();
}


}  // namespace plab::editor
