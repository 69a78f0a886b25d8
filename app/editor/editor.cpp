// The live editor (editor/editor.h). Wires the GLFW window,
// the renderer (scene into its framebuffer, blitted into the viewport), Dear ImGui's backends, the
// ui panels and the shader file watcher. Panels change a core state; GL work happens only here.
// [SECTION] helpers   [SECTION] the Editor class   [SECTION] editor: document   [SECTION] editor: hot reload
// [SECTION] editor: seeing the math   [SECTION] editor: frame   [SECTION] editor: loop
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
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

#include "editor/harness.h"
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
#include "io/mesh_io.h"
#include "io/preset_io.h"
#include "io/texture_set.h"
#include "platform/file_watcher.h"
#include "platform/glfw_window.h"
#include "platform/thread_priority.h"
#include "ui/editor_state.h"
#include "ui/heat_map_job.h"
#include "ui/panels.h"
#include "ui/structure_job.h"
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

std::vector<ui::LogMessage> toLog(const std::vector<CompileMessage>& messages) {
    std::vector<ui::LogMessage> out;
    for (const auto& m : messages) out.push_back({m.file, m.line, m.severity, m.text});
    return out;
}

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
class Editor : public ReloadHost, public HarnessHost {
public:
    Editor(const EditorOptions& options, LoadedScene scene);
    int run();

private:
    void adoptScene(LoadedScene scene);
    bool tryOpen(const std::string& path);
    void openTextureSet(const std::string& where);
    void openDropped(const std::vector<std::string>& paths);
    void openMeshFile(const std::string& path);
    bool save(const std::string& path);
    void updateDirty();
    void applyChanges(const ui::Changes& changes) override;
    // ReloadHost (editor/shader_reload.h): what hot reload reads and shows.
    Renderer& renderer() override { return mRenderer; }
    Preset drawnView() override { return drawableView(false); }
    Preset documentView() override { return ui::viewPreset(mState); }
    float interactiveScale() const override { return mGovernor.interactiveScale(); }
    uint64_t sceneGeneration() const override { return mSceneGeneration; }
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
    void noteBuildFailure(const std::exception& e);
    void handleRequests(bool& quit);
    void drawFrame(const std::string& capturePath, bool fullResolution = false);
    void renderScene(bool fullResolution);
    bool settled(Clock::time_point now) const { return msBetween(mLastChange, now) >= kDefaultSettleMs; }
    bool reducedOnScreen() const { return mDrawnScale < 1.0f; }
    void writeScreenshot(const std::string& path);
    void updatePixelProbe();
    void updateHeatMap();
    void startHeatMapJob(glm::ivec2 size);
    void takeHeatMapRows();
    void updateSweeps();
    void startSweep(bool accuracy);
    void finishAccuracy();
    void finishCheapest();
    bool jobsActive() const {
        return mStructures.running() || mHeatJob.active() || mAccuracySweep || mCheapestSweep;
    }
    // GL work for the next frame: a sweep's unit, or the heat map's next band of targets to read
    // back (else the work in flight waits for its worker, or there is none).
    bool workWantsFrame() const {
        return (mAccuracySweep && !mAccuracySweep->waiting()) || (mCheapestSweep && !mCheapestSweep->waiting()) ||
               mHeatJob.wantsRows();
    }
    Preset drawableView(bool exactScale);
    void pollStructures(int& framesToDraw);
    void sceneChanged();
    void log(const std::string& line) const;
    void logShaderEditorEvents() override;
    void noteVariant();
    float medianScale() const {
        if (mInteractiveScales.empty()) return 1.0f;
        std::vector<float> s = mInteractiveScales;
        std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(s.size() / 2), s.end());
        return s[s.size() / 2];
    }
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
    HeightMap mHeightMap;
    Image mAlbedo;
    Image mNormalMap;  // decoded; empty when the preset names none
    Preset mUploaded;  // the preset whose maps are on the GPU: restored when new maps fail to load
    bool mSceneStale = true;  // the renderer's framebuffer must be drawn again

    // Seeing the math: what the probe and the heat maps are computed from.
    // mHeightMap (a copy) and its solver for the document's wrap, shared with the workers below.
    std::shared_ptr<const ui::SolverScene> mExact;
    Mesh mMesh;                               // the document's mesh (CPU ray casts)
    uint64_t mRenderGeneration = 0;           // bumped by every render of the scene
    std::optional<std::pair<glm::ivec2, uint64_t>> mProbedAt;  // pixel and generation of panels.math.pixel
    uint64_t mHeatGeneration = ~uint64_t(0);
    GLuint mHeatTexture = 0;
    std::unique_ptr<Renderer> mBench;  // the accuracy check's own low-resolution renderer
    // Long work off the UI thread (issue 16 item 2): the error heat map's exact hits on a worker,
    // filled in as bands arrive; the accuracy panel's sweeps one GL unit a frame, their exact hits
    // on a worker. A change to the document (mDocumentVersion) cancels the heat map's job (a new
    // frame starts another) and restarts a sweep on the new view.
    ui::HeatMapJob mHeatJob;
    Clock::time_point mHeatStart;
    int mHeatFrames = 0;  // frames drawn while it filled
    int mHeatReadRows = 32;     // target rows read back a frame (adapts to the readback's speed)
    double mHeatReadMs = 0.0;   // spent reading back for the job in flight
    std::unique_ptr<AccuracySweep> mAccuracySweep;
    std::unique_ptr<CheapestSweep> mCheapestSweep;
    uint64_t mDocumentVersion = 0;  // bumped by every change to the view, scene or maps
    uint64_t mSweepVersion = 0;     // the version the sweep in flight measures
    Clock::time_point mSweepStart;
    int mSweepFrames = 0;
    bool mSweepFrame = false;  // this frame did a sweep's GL work
    TechniqueSettings mStatsTechnique;  // frame stats reset when it changes

    // Reduced-resolution frames while interacting (core/frame_budget.h): a frame that changes the
    // view, scene or program renders at the governor's scale, upscaled into the viewport; once
    // nothing changed for kDefaultSettleMs the full-resolution frame (plab render's picture) follows.
    ResolutionGovernor mGovernor;
    float mDrawnScale = 1.0f;           // the scene frame on screen
    Clock::time_point mLastChange;      // the last scene frame drawn for a change
    bool mSceneRendered = false;        // this frame rendered the scene (mSceneMs is its time)
    double mSceneMs = 0.0;
    bool mSpinning = false;             // --spin: this frame turns the camera
    int mReducedFrames = 0;             // scene frames drawn below full resolution
    float mMinScale = 1.0f;             // the lowest scale drawn
    std::vector<float> mInteractiveScales;  // the scale of every frame drawn because something changed
    std::optional<uint32_t> mLoggedVariant;  // the variant key last logged

    // Structures (cone map, distance volume, pyramid) are built by a worker (ui/structure_job.h);
    // meanwhile the renderer draws a fallback technique (drawableView) and the status line says so.
    uint64_t mMapHash = 0;  // mHeightMap.contentHash(), once per map
    ui::StructureJob mStructures{[] { GlfwWindow::postEmptyEvent(); }};
    std::optional<TechniqueSettings> mLastDrawable;  // the last technique drawn with its structures (this map)
    int mFramesWhileBuilding = 0;
    std::optional<TechniqueKind> mLoggedFallback;  // the technique whose fallback was last logged

    uint64_t mSceneGeneration = 0;  // bumped with every new scene: the warm trial loads it again
    std::unique_ptr<ShaderReload> mReload;  // hot reload (editor/shader_reload.h)
};

// [SECTION] editor: document ---------------------------------------------------------------------
Editor::Editor(const EditorOptions& options, LoadedScene scene)
    : mOptions(options),
      mWindow("plab", options.windowSize.x, options.windowSize.y),
      mImGui(mWindow.handle()),
      mRenderer(findShaderDir(options.shaders)) {
    ui::Worker::setThreadStart([] { lowerThisThreadPriority(); });  // workers yield to the frames
    mKeys = {GLFW_KEY_F5, GLFW_KEY_R, GLFW_KEY_F12, GLFW_KEY_HOME, GLFW_KEY_S, GLFW_KEY_O, GLFW_KEY_Q, GLFW_KEY_Z,
             GLFW_KEY_Y};
    mState.presetPath = scene.preset.path;
    adoptScene(std::move(scene));
    ReloadOptions reload;
    reload.frameLimitSeconds = options.frameLimitSeconds;
    reload.warm = options.trial == EditorOptions::Trial::Warm;
    reload.watchPolling = options.watchPolling;
    reload.wake = [] { GlfwWindow::postEmptyEvent(); };
    mReload = std::make_unique<ShaderReload>(*this, std::move(reload));
    const std::vector<std::string>& watched = mReload->watchedFiles();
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

void Editor::logShaderEditorEvents() {
    for (const std::string& e : mPanels.shaderEditor.takeEvents()) {
        log("shader editor: " + e);
        mState.statusLine = "shader editor: " + e;
    }
}

// The variant the renderer draws, for the Variants panel; logged when it changes.
void Editor::noteVariant() {
    mState.rendererVariantKey = mRenderer.variant().key();
    if (mLoggedVariant == mState.rendererVariantKey) return;
    mLoggedVariant = mState.rendererVariantKey;
    log("variant " + ui::variantSummary(mRenderer.variant(), mRenderer.effects()));
}

void Editor::log(const std::string& line) const {
    if (!mOptions.logReloads) return;
    fmt::print("{}\n", line);
    std::fflush(stdout);
}

// Makes a loaded scene the document. Shader build failures leave the last good program drawing.
void Editor::adoptScene(LoadedScene scene) {
    mState.preset = scene.preset;
    mState.homeCamera = scene.preset.camera;
    mState.savedJson = presetToJson(scene.preset, mState.presetPath);
    mState.dirty = false;
    mState.history.reset(mState.preset);  // a new document: nothing to undo
    mHeightMap = std::move(scene.heightMap);
    mMapHash = mHeightMap.contentHash();
    mLastDrawable.reset();
    mAlbedo = std::move(scene.albedo);
    mNormalMap = std::move(scene.normalMap);
    mUploaded = mState.preset;
    sceneChanged();
    if (!mState.presetPath.empty()) ui::pushRecent(mState.recent, mState.presetPath);
    try {
        mRenderer.setScene(drawableView(true), mHeightMap, mAlbedo, mNormalMap);
    } catch (const std::runtime_error& e) {
        noteBuildFailure(e);
    }
    mSceneStale = true;
    mWindow.setTitle(ui::windowTitle(mState));
}

bool Editor::tryOpen(const std::string& path) {
    try {
        LoadedScene scene = loadScene(path);
        mState.presetPath = path;
        adoptScene(std::move(scene));
        mState.statusLine = "opened " + path;
        return true;
    } catch (const std::exception& e) {
        mState.statusLine = fmt::format("cannot open: {}", e.what());
        return false;
    }
}

// A folder or an image of a texture set (or a base name picked in the controls): its maps replace
// the document's (io/texture_set.h applyTextureSet), and the status line says what was found.
void Editor::openTextureSet(const std::string& where) {
    try {
        const TextureSet set = findTextureSet(where);
        applyTextureSet(set, mState.preset);
        mState.statusLine = "texture set " + set.summary();
        log(mState.statusLine);
        ui::Changes maps;
        maps.maps = true;
        applyChanges(maps);  // a map that does not load: "maps: ..." and the previous maps kept
    } catch (const TextureSetError& e) {
        mState.statusLine = e.what();
        log(mState.statusLine);
    }
}

// A mesh file dropped on the window replaces the mesh (framed like a preset without a camera
// position, as the mesh panel's Open does); one that does not load leaves the scene as it was.
void Editor::openMeshFile(const std::string& path) {
    try {
        auto mesh = std::make_shared<const Mesh>(loadMeshFile(path));
        mState.preset.mesh.file = path;
        mState.preset.mesh.fileMesh = mesh;
        const MeshBounds b = meshBounds(*mesh);
        frameBounds(mState.preset.camera, b.lo, b.hi);
        mState.statusLine = "mesh file " + path;
        log(mState.statusLine);
        ui::Changes scene;
        scene.scene = true;
        applyChanges(scene);
    } catch (const MeshFileError& e) {
        mState.statusLine = e.what();
        log(mState.statusLine);
    }
}

// Whatever was dropped on the window, by what it is: a folder or an image opens a texture set, a
// mesh file (.gltf .glb .obj .fbx) replaces the mesh, anything else (a preset) is opened as a
// document. The last path dropped wins.
void Editor::openDropped(const std::vector<std::string>& paths) {
    const std::string& path = paths.back();
    std::error_code ec;
    std::string ext = std::filesystem::path(path).extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    const bool image = std::find(kTextureExtensions.begin(), kTextureExtensions.end(), ext) != kTextureExtensions.end();
    const bool mesh = ext == "gltf" || ext == "glb" || ext == "obj" || ext == "fbx";
    if (std::filesystem::is_directory(path, ec) || image)
        openTextureSet(path);
    else if (mesh)
        openMeshFile(path);
    else
        tryOpen(path);
}

bool Editor::save(const std::string& path) {
    try {
        savePreset(mState.preset, path);  // temporary file + rename; refuses what would not load
        mState.presetPath = path;
        mState.savedJson = presetToJson(mState.preset, path);
        ui::pushRecent(mState.recent, path);
        mState.statusLine = "saved " + path;
        updateDirty();
        log("saved " + path);
        return true;
    } catch (const std::exception& e) {
        mState.statusLine = fmt::format("not saved: {}", e.what());
        return false;
    }
}

void Editor::updateDirty() {
    mState.dirty = presetToJson(mState.preset, mState.presetPath) != mState.savedJson;
    mWindow.setTitle(ui::windowTitle(mState));
}

void Editor::applyChanges(const ui::Changes& changes) {
    if (!changes.any()) return;
    ++mDocumentVersion;
    try {
        if (changes.maps) {
            try {
                HeightMap heightMap = loadHeightMap(mState.preset.heightMap);
                Image albedo = loadAlbedo(mState.preset.albedo, heightMap);
                Image normalMap = mState.preset.normalMap ? loadNormalMap(*mState.preset.normalMap) : Image();
                mHeightMap = std::move(heightMap);
                mMapHash = mHeightMap.contentHash();
                mLastDrawable.reset();
                mAlbedo = std::move(albedo);
                mNormalMap = std::move(normalMap);
            } catch (const std::exception& e) {
                mState.statusLine = fmt::format("maps: {}", e.what());
                mState.preset.heightMap = mUploaded.heightMap;
                mState.preset.albedo = mUploaded.albedo;
                mState.preset.normalMap = mUploaded.normalMap;
                return;
            }
        }
        if (changes.maps || changes.scene) {
            mRenderer.setScene(drawableView(true), mHeightMap, mAlbedo, mNormalMap);
            sceneChanged();
        }
        else
            mRenderer.setView(drawableView(false));
        mUploaded = mState.preset;
    } catch (const std::runtime_error& e) {
        noteBuildFailure(e);
    }
    mSceneStale = true;
    updateDirty();
}

// The view the renderer may draw now: the document's when its technique's structures are built;
// else (the worker starts or goes on building them) the last technique drawn with its structures
// on this map, or pom, with the document's relief and camera. `exactScale`: a new scene uploads the
// distance volume for the current height scale (a view change keeps and rescales the uploaded one).
Preset Editor::drawableView(bool exactScale) {
    Preset v = ui::viewPreset(mState);
    const ui::StructureKey key = ui::structureKey(v.technique, mHeightMap, mMapHash, v.wrap, exactScale);
    if (mStructures.ready(key, v.technique, mHeightMap, v.wrap)) {
        mLastDrawable = v.technique;
        return v;
    }
    TechniqueSettings fallback;
    fallback.kind = TechniqueKind::Pom;
    if (mLastDrawable &&
        mStructures.built(ui::structureKey(*mLastDrawable, mHeightMap, mMapHash, v.wrap, exactScale)))
        fallback = *mLastDrawable;
    fallback.heightScale = v.technique.heightScale;
    fallback.referencePlane = v.technique.referencePlane;
    if (mLoggedFallback != v.technique.kind) {
        log(fmt::format("structure building: {} for {}; drawing {} meanwhile", mStructures.buildingName(),
                        techniqueName(v.technique.kind), techniqueName(fallback.kind)));
        mLoggedFallback = v.technique.kind;
    }
    v.technique = fallback;
    return v;
}

// Once a loop: a finished structure is uploaded (Renderer::setView finds it in the core's cache) and
// the document's technique drawn; the status line says what is on its way meanwhile.
void Editor::pollStructures(int& framesToDraw) {
    switch (mStructures.poll()) {
        case ui::StructureJob::Poll::Finished:
            log(fmt::format("structure ready: {} frames drawn meanwhile", mFramesWhileBuilding));
            mFramesWhileBuilding = 0;
            mLoggedFallback.reset();
            try {
                mRenderer.setView(drawableView(false));
            } catch (const std::runtime_error& e) {
                noteBuildFailure(e);
            }
            mSceneStale = true;
            mState.statusLine = "structures ready";
            framesToDraw = std::max(framesToDraw, 1);
            break;
        case ui::StructureJob::Poll::Failed:
            mState.statusLine = "cannot build: " + mStructures.error();
            log(mState.statusLine);
            framesToDraw = std::max(framesToDraw, 1);
            break;
        case ui::StructureJob::Poll::Running:
            mState.statusLine = fmt::format("{} for {} on its way ({:.0f}%, {:.1f} s): drawing {} meanwhile",
                                            mStructures.buildingName(), techniqueName(mState.preset.technique.kind),
                                            100.0f * mStructures.progress(), mStructures.elapsedSeconds(),
                                            techniqueName(mRenderer.variant().technique));
            break;
        default: break;
    }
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
    ++mSceneGeneration;
    mExact = std::make_shared<const ui::SolverScene>(mHeightMap, mState.preset.wrap);
    ++mDocumentVersion;
    mMesh = makeMesh(mState.preset.mesh);
    mProbedAt.reset();
    mPanels.math.heatDirty = true;
    mPanels.math.frames.reset();
    mGovernor.reset();  // a new scene's cost is learnt from its own frames
}

// To, E, uv and steps at the probed pixel from the renderer's float targets (attachments 1 and 2,
// one texel each), then the CPU probe of every technique and the cross-section built from it.
void Editor::updatePixelProbe() {
    ui::MathView& math = mPanels.math;
    // The last full-resolution answer stays until the view settles; while a structure is built the
    // CPU twins (every technique, structures included) would build it again here, on the UI thread.
    if (reducedOnScreen() || mStructures.running()) return;
    const std::optional<glm::ivec2> pixel = ui::probedPixel(math);
    const glm::ivec2 size = mRenderer.framebufferSize();
    if (!pixel || pixel->x >= size.x || pixel->y >= size.y) {
        math.pixel.reset();
        mProbedAt.reset();
        return;
    }
    if (mProbedAt && mProbedAt->first == *pixel && mProbedAt->second == mRenderGeneration &&
        math.pixel && math.pixel->pinned == bool(math.pinned))
        return;
    mProbedAt = std::make_pair(*pixel, mRenderGeneration);
    float uvTo[4] = {}, eyeSteps[4] = {};
    glBindFramebuffer(GL_READ_FRAMEBUFFER, mRenderer.framebuffer());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    const int glRow = size.y - 1 - pixel->y;  // GL rows count from the bottom
    glNamedFramebufferReadBuffer(mRenderer.framebuffer(), GL_COLOR_ATTACHMENT1);
    glReadPixels(pixel->x, glRow, 1, 1, GL_RGBA, GL_FLOAT, uvTo);
    glNamedFramebufferReadBuffer(mRenderer.framebuffer(), GL_COLOR_ATTACHMENT2);
    glReadPixels(pixel->x, glRow, 1, 1, GL_RGBA, GL_FLOAT, eyeSteps);
    glNamedFramebufferReadBuffer(mRenderer.framebuffer(), GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);

    ui::PixelProbe p;
    p.pixel = *pixel;
    p.pinned = bool(math.pinned);
    p.current = mState.preset.technique.kind;
    p.mapWidth = mHeightMap.width();
    p.mapHeight = mHeightMap.height();
    p.surface = std::isfinite(uvTo[0]) && std::isfinite(uvTo[2]) && std::isfinite(eyeSteps[2]);
    if (p.surface) {
        p.gpuUv = {uvTo[0], uvTo[1]};
        p.To = {uvTo[2], uvTo[3]};
        p.eyeTS = {eyeSteps[0], eyeSteps[1], eyeSteps[2]};
        p.gpuSteps = int(eyeSteps[3]);
        const Preset view = ui::viewPreset(mState);
        const CameraFrame camera = cameraFrame(view.camera, float(size.x) / float(size.y));
        std::optional<glm::vec3> light;
        if (view.light) light = view.light->direction;
        p.frame = ui::fragmentFrame(mMesh, camera, size, *pixel, light);
        std::vector<TechniqueKind> kinds;
        for (int k = 0; k < kTechniqueCount; ++k) kinds.push_back(TechniqueKind(k));
        p.probe = probeFragment(mState.preset.technique, mExact->solver, p.To, p.eyeTS, kinds);
        p.section = buildCrossSection(p.probe, mState.preset.technique, mHeightMap, mState.preset.wrap);
    }
    if (mOptions.logProbe) {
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
void Editor::updateHeatMap() {
    ui::MathView& math = mPanels.math;
    if (mHeatJob.active() && (math.heatMap != ui::HeatMapView::Error || mHeatJob.frame() != mRenderGeneration)) {
        mHeatJob.cancel();  // joins within one sample's walk
        math.heatFraction = 1.0f;
        log(fmt::format("heat map: exact hits cancelled after {:.0f} ms ({} frames): the frame changed",
                        msBetween(mHeatStart, Clock::now()), mHeatFrames));
    }
    if (math.heatMap == ui::HeatMapView::Off || reducedOnScreen()) return;  // full-resolution frames only
    if (math.heatDirty || mHeatGeneration != mRenderGeneration) {
        math.heatDirty = false;
        mHeatGeneration = mRenderGeneration;
        if (math.heatMap == ui::HeatMapView::Error) {
            startHeatMapJob(mRenderer.framebufferSize());
        } else {
            const RenderTargets t = mRenderer.readback(true);
            HeatMapOptions options;
            options.alpha = math.heatAlpha;
            options.kind = HeatMapKind::Steps;
            HeatMapImage image = buildHeatMap(t.eyeSteps, nullptr, options);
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
            if (mOptions.logProbe)
                fmt::print("heatmap steps {}x{} legend={}..{} data_max={:.4f} pixels={} undefined={}\n",
                           t.eyeSteps.width, t.eyeSteps.height, math.heatLegend.legendMin, math.heatLegend.legendMax,
                           math.heatLegend.dataMax, math.heatLegend.pixels, math.heatLegend.undefined);
        }
    }
    if (mHeatJob.active()) takeHeatMapRows();
}

void Editor::startHeatMapJob(glm::ivec2 size) {
    const Clock::time_point startMs = Clock::now();
    ui::MathView& math = mPanels.math;
    const int w = size.x, h = size.y;
    ui::HeatMapRequest r;
    r.scene = mExact;
    r.width = w;
    r.height = h;
    const TechniqueSettings s = mState.preset.technique.sanitized();
    r.heightScale = s.heightScale;
    r.referencePlane = s.referencePlane;
    r.stride = math.errorStride;
    r.options.kind = math.errorInPixels ? HeatMapKind::ErrorPx : HeatMapKind::Error;
    r.options.legendMax = math.errorLegendMax;
    r.options.alpha = math.heatAlpha;
    r.frame = mRenderGeneration;
    if (mHeatJob.active())
        log(fmt::format("heat map: exact hits restarted after {:.0f} ms ({} frames): the settings changed",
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
    log(fmt::format("heat map: exact hits started for frame {} ({}x{}, every {} px; job {:.1f} ms, texture {:.1f} ms)",
                    mRenderGeneration, w, h, math.errorStride, jobMs, msBetween(texStart, Clock::now())));
}

// The rows the worker has finished since the last frame go into the texture; once all are, the
// legend takes the final counts.
void Editor::takeHeatMapRows() {
    ui::MathView& math = mPanels.math;
    ++mHeatFrames;
    if (mHeatJob.wantsRows()) {
        // The frame's targets a band a frame (a whole float target takes ~0.1 s to read back on
        // llvmpipe at 1280x720), sized to take about kHeatReadMs.
        constexpr double kHeatReadMs = 6.0;
        const int begin = mHeatJob.rowsSupplied();
        const int end = std::min(begin + mHeatReadRows, mHeatJob.height());
        const Clock::time_point start = Clock::now();
        const RenderTargets band = mRenderer.readbackRayTargets(begin, end);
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
        mState.statusLine = "heat map failed: " + rows.error;
        log(mState.statusLine);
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
    log(fmt::format("heat map: exact hits {}x{} (every {} px) done in {:.0f} ms, {} frames drawn meanwhile, "
                    "readback {:.0f} ms over them",
                    bands->exact().gridWidth, bands->exact().gridHeight, bands->exact().stride,
                    msBetween(mHeatStart, Clock::now()), mHeatFrames, mHeatReadMs));
    if (mOptions.logProbe)
        fmt::print("heatmap error {}x{} legend={}..{} data_max={:.4f} pixels={} undefined={}\n",
                   bands->image().rgba.width, bands->image().rgba.height, math.heatLegend.legendMin,
                   math.heatLegend.legendMax, math.heatLegend.dataMax, math.heatLegend.pixels,
                   math.heatLegend.undefined);
}

// The accuracy panel's sweeps (editor/sweeps.h), one unit a frame. A request (the panel's buttons,
// --run-accuracy, --run-cheapest) replaces the sweep in flight; a change to the document restarts
// it on the new view; Cancel drops it.
void Editor::updateSweeps() {
    ui::MathView& math = mPanels.math;
    mSweepFrame = false;
    if (std::exchange(math.cancelSweepRequested, false) && (mAccuracySweep || mCheapestSweep)) {
        const std::string what = mAccuracySweep ? "accuracy check" : "cheapest setting";
        mAccuracySweep.reset();
        mCheapestSweep.reset();
        mState.statusLine = what + " cancelled";
        log(mState.statusLine);
    }
    if (std::exchange(math.accuracyRequested, false)) startSweep(true);
    if (std::exchange(math.cheapestRequested, false)) startSweep(false);
    if ((mAccuracySweep || mCheapestSweep) && mSweepVersion != mDocumentVersion) {
        log(fmt::format("{}: the view changed after {:.0f} ms; restarted on the new view",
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
            mState.statusLine = math.cheapestNote;
            log("cheapest: " + math.cheapestNote);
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
void Editor::startSweep(bool accuracy) {
    mAccuracySweep.reset();  // cancels and joins its worker
    mCheapestSweep.reset();
    if (!mBench) mBench = std::make_unique<Renderer>(mRenderer.shaderDir());
    Preset view = ui::viewPreset(mState);
    if (accuracy) {
        view.renderSize = glm::clamp(view.renderSize / 4, glm::ivec2(32), glm::ivec2(480));
        view.effects = {};
        view.normalMap.reset();  // unlit: nothing reads it
        mAccuracySweep = std::make_unique<AccuracySweep>(view, mExact, mAlbedo);
    } else {
        const glm::ivec2 full = view.renderSize;
        const float shrink = std::min(1.0f, 320.0f / float(std::max(full.x, full.y)));
        const glm::ivec2 size = glm::max(glm::ivec2(glm::round(glm::vec2(full) * shrink)), glm::ivec2(8));
        mCheapestSweep =
            std::make_unique<CheapestSweep>(view, mExact, mAlbedo, double(mPanels.math.errorBudgetTexels), size);
    }
    mSweepVersion = mDocumentVersion;
    mSweepStart = Clock::now();
    mSweepFrames = 0;
}

void Editor::finishAccuracy() {
    ui::MathView& math = mPanels.math;
    ui::AccuracyReport report = mAccuracySweep->report();
    mAccuracySweep.reset();
    log(fmt::format("accuracy check: done in {:.0f} ms, {} frames drawn meanwhile", msBetween(mSweepStart, Clock::now()),
                    mSweepFrames));
    if (mOptions.logProbe) {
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
void Editor::finishCheapest() {
    ui::MathView& math = mPanels.math;
    const TuneResult r = mCheapestSweep->result();
    const glm::ivec2 size = mCheapestSweep->size();
    const double budget = mCheapestSweep->budget();
    mCheapestSweep.reset();
    log(fmt::format("cheapest setting: sweep done in {:.0f} ms, {} frames drawn meanwhile",
                    msBetween(mSweepStart, Clock::now()), mSweepFrames));
    if (r.chosen < 0) {
        const TuneCandidate& best = r.candidates[size_t(r.mostAccurate)];
        math.cheapestNote = fmt::format("No setting meets p99 <= {:g} texels in this view ({}x{}); the most "
                                        "accurate is {} (p99 {:.3g}). Nothing changed.",
                                        budget, size.x, size.y, best.setting.label(), best.worstP99);
    } else {
        const TuneCandidate& c = r.candidates[size_t(r.chosen)];
        const std::string what = fmt::format("cheapest meeting {:g} texels: {}", budget, c.setting.label());
        ui::applyTechniqueUndoably(mState, c.setting.apply(mState.preset.technique), what);
        math.cheapestNote = fmt::format("Applied {} (p99 {:.3g} texels, {:.1f} fetches/px over this view at "
                                        "{}x{}, of {} settings). Ctrl+Z undoes.",
                                        c.setting.label(), c.worstP99, c.fetches, size.x, size.y,
                                        r.candidates.size());
        ui::Changes changes;
        changes.view = true;
        applyChanges(changes);
    }
    mState.statusLine = math.cheapestNote;
    log("cheapest: " + math.cheapestNote);
}

// [SECTION] editor: frame ------------------------------------------------------------------------
// The scene: at the governor's scale when this frame changed it, at full resolution when asked (a
// screenshot) or once nothing changed for the settle time after a reduced frame; else the frame on
// screen stays. Timed with glFinish and a steady clock (llvmpipe has no meaningful timer queries).
void Editor::renderScene(bool fullResolution) {
    mSceneRendered = false;
    const Clock::time_point now = Clock::now();
    float scale = 1.0f;
    if (mSceneStale) {
        mLastChange = now;
        if (!fullResolution) scale = mGovernor.interactiveScale();
    } else if (mReload->pin() || !(reducedOnScreen() && (fullResolution || settled(now)))) {
        return;
    }
    const glm::ivec2 full = ui::viewPreset(mState).renderSize;
    const auto& pin = mReload->pin();
    if (pin) scale = pin->second;  // the full frame is still being tried
    mRenderer.setRenderSize(pin ? pin->first : scaledSize(full, scale));
    const Clock::time_point start = Clock::now();
    mRenderer.render(true);
    mSceneMs = msBetween(start, Clock::now());
    mSceneRendered = true;
    if (mSceneStale && !fullResolution) mInteractiveScales.push_back(scale);
    if (scale < 1.0f) {
        ++mReducedFrames;
        mMinScale = std::min(mMinScale, scale);
    } else if (reducedOnScreen()) {
        log(fmt::format("settled: full resolution {}x{} after {} reduced frames (lowest scale {:.2f})", full.x,
                        full.y, mReducedFrames, mMinScale));
    }
    mDrawnScale = scale;
    mSceneStale = false;
    ++mRenderGeneration;
}

void Editor::drawFrame(const std::string& capturePath, bool fullResolution) {
    const Clock::time_point frameStart = Clock::now();
    if (mStructures.running()) ++mFramesWhileBuilding;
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
    mGovernor.setBudgetMs(mPanels.math.frameBudgetMs);
    if (mSpinning) {
        ui::orbitCamera(mState.preset.camera, {-float(mState.viewportSize.x) / 360.0f, 0.0f}, mState.viewportSize);
        changes.view = true;
    }
    applyChanges(changes);
    // A slider, a text field or a viewport drag held is one step, committed when it is let go.
    mState.history.observe(mState.preset, ImGui::IsAnyItemActive() || mPanels.dragButton >= 0);
    const TechniqueSettings technique = mState.preset.technique.sanitized();
    if (changes.maps || changes.scene || technique != mStatsTechnique) {
        mPanels.math.frames.reset();  // a parameter changed: new stats
        mStatsTechnique = technique;
    }

    // The scene is drawn before the math panels, which read its targets at the probed pixel.
    renderScene(fullResolution);
    mPanels.math.resolutionScale = mDrawnScale;
    mPanels.math.renderSize = mRenderer.framebufferSize();
    updatePixelProbe();
    updateHeatMap();
    updateSweeps();
    // A sweep's frame says nothing about the scene's cost: the governor does not learn from it.
    const bool sweep = mSweepFrame;
    if (ui::Changes undone; std::exchange(mPanels.math.undoRequested, false) && ui::undoLast(mState, &undone)) {
        mState.statusLine = "undone";
        applyChanges(undone);
    }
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
    if (mSceneRendered && !sweep) mGovernor.noteFrame(mDrawnScale, mSceneMs, frameMs);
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
    if (r.open) tryOpen(*r.open);
    if (r.textureSet) openTextureSet(*r.textureSet);
    if (r.saveAs) save(*r.saveAs);
    if (r.save) {
        if (mState.presetPath.empty()) {
            mPanels.saveAsOpen = true;
            r.quitNow = false;  // nothing saved yet: stay
        } else if (!save(mState.presetPath)) {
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
        if (reducedOnScreen()) {
            settleWait = std::max(0.0, kDefaultSettleMs - msBetween(mLastChange, Clock::now())) / 1000.0;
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
        pollStructures(framesToDraw);
        if (auto dropped = mWindow.takeDroppedPaths(); !dropped.empty()) {
            openDropped(dropped);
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
                if (!mOptions.saveAs.empty() && !save(mOptions.saveAs)) {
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
    const std::string summary = stats.summary({mState.viewportSize.x, mState.viewportSize.y, mGovernor.budgetMs(),
                                               mReducedFrames, mMinScale, framesDrawn, medianScale()});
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
