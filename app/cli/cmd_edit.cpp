// `plab [edit] [PRESET] [--frames N] [--screenshot FILE]`: the live editor. Wires the GLFW window,
// the renderer (scene into its framebuffer, blitted into the viewport), Dear ImGui's backends, the
// ui panels and the shader file watcher. Panels change a core state; GL work happens only here.
// [SECTION] options   [SECTION] editor: document   [SECTION] editor: hot reload
// [SECTION] editor: frame   [SECTION] editor: loop   [SECTION] registration
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include <fmt/format.h>

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include "cli/common.h"
#include "gl/shader_source.h"
#include "io/image_io.h"
#include "io/preset_io.h"
#include "platform/file_watcher.h"
#include "platform/glfw_window.h"
#include "ui/editor_state.h"
#include "ui/panels.h"

namespace plab::cli {

// [SECTION] options ------------------------------------------------------------------------------
namespace {

using Clock = std::chrono::steady_clock;

int64_t nsOf(Clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}
double msBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

struct EditOptions {
    std::string preset;
    int frames = 0;
    std::string screenshot;
    std::string window = "1280x720";
    double idleTestSeconds = 0.0;
    bool logReloads = false;
    bool watchPolling = false;
    std::string saveAs;  // scripted runs: save the preset here after the last frame (as Ctrl+S would)
    bool spin = false;  // scripted orbit: the camera turns 1 degree a frame (frame timing)
};

std::string defaultPresetPath() {
    if (std::filesystem::exists("presets/default.json")) return "presets/default.json";
    return std::string(PLAB_SOURCE_DIR) + "/presets/default.json";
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

class Editor {
public:
    Editor(const EditOptions& options, const GlobalOptions& global, LoadedScene scene);
    int run();

private:
    void adoptScene(LoadedScene scene);
    bool tryOpen(const std::string& path);
    bool save(const std::string& path);
    void updateDirty();
    void applyChanges(const ui::Changes& changes);
    void reloadShaders(const std::vector<FileChange>& changes);
    void noteBuildFailure(const std::exception& e);
    void handleRequests(bool& quit);
    void drawFrame(const std::string& capturePath);
    void writeScreenshot(const std::string& path);
    void log(const std::string& line) const;
    glm::ivec2 framebufferSize() const {
        const GlfwWindow::Size s = mWindow.framebufferSize();
        return {s.width, s.height};
    }

    EditOptions mOptions;
    GlfwWindow mWindow;
    ImGuiSession mImGui;
    Renderer mRenderer;
    std::unique_ptr<FileWatcher> mWatcher;
    std::vector<std::string> mWatchedFiles;

    ui::EditorState mState;
    ui::PanelState mPanels;
    ui::ShortcutKeys mKeys;
    HeightMap mHeightMap;
    Image mAlbedo;
    Preset mUploaded;  // the preset whose maps are on the GPU: restored when new maps fail to load
    bool mSceneStale = true;  // the renderer's framebuffer must be drawn again

    struct PendingReloadLog {
        bool ok = false;
        Clock::time_point event, confirmed, compileStart, compiled;
        std::vector<ui::LogMessage> errors;
    };
    std::optional<PendingReloadLog> mPendingLog;  // printed once a frame with the result is drawn
};

// [SECTION] editor: document ---------------------------------------------------------------------
Editor::Editor(const EditOptions& options, const GlobalOptions& global, LoadedScene scene)
    : mOptions(options),
      mWindow("plab", parseSize(options.window, "--window").x, parseSize(options.window, "--window").y),
      mImGui(mWindow.handle()),
      mRenderer(findShaderDir(global.shaders)) {
    mKeys = {GLFW_KEY_F5, GLFW_KEY_R, GLFW_KEY_F12, GLFW_KEY_HOME, GLFW_KEY_S, GLFW_KEY_O, GLFW_KEY_Q};
    mState.presetPath = scene.preset.path;
    adoptScene(std::move(scene));
    FileWatcherOptions watch;
    watch.forcePolling = options.watchPolling;
    mWatchedFiles = mRenderer.shaderFiles();
    mWatcher = std::make_unique<FileWatcher>(mWatchedFiles, [] { GlfwWindow::postEmptyEvent(); }, watch);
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
    mHeightMap = std::move(scene.heightMap);
    mAlbedo = std::move(scene.albedo);
    mUploaded = mState.preset;
    if (!mState.presetPath.empty()) ui::pushRecent(mState.recent, mState.presetPath);
    try {
        mRenderer.setScene(ui::viewPreset(mState), mHeightMap, mAlbedo);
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
    try {
        if (changes.maps) {
            try {
                mHeightMap = loadHeightMap(mState.preset.heightMap);
                mAlbedo = loadAlbedo(mState.preset.albedo, mHeightMap);
            } catch (const std::exception& e) {
                mState.statusLine = fmt::format("height map: {}", e.what());
                mState.preset.heightMap = mUploaded.heightMap;
                mState.preset.albedo = mUploaded.albedo;
                return;
            }
        }
        if (changes.maps || changes.scene)
            mRenderer.setScene(ui::viewPreset(mState), mHeightMap, mAlbedo);
        else
            mRenderer.setView(ui::viewPreset(mState));
        mUploaded = mState.preset;
    } catch (const std::runtime_error& e) {
        noteBuildFailure(e);
    }
    mSceneStale = true;
    updateDirty();
}

// [SECTION] editor: hot reload -------------------------------------------------------------------
void Editor::noteBuildFailure(const std::exception& e) {
    mState.shaders.ok = false;
    mState.shaders.messages = ui::parseFormattedLog(e.what());
    ++mState.shaders.failures;
}

// Rebuilds the current variant; the renderer keeps the last good program on failure.
void Editor::reloadShaders(const std::vector<FileChange>& changes) {
    PendingReloadLog pending;
    pending.compileStart = Clock::now();
    pending.event = pending.confirmed = pending.compileStart;  // on demand: no file event
    for (const auto& c : changes) {
        pending.event = std::min(pending.event, c.firstEvent);
        pending.confirmed = std::min(pending.confirmed, c.confirmed);
    }
    const Renderer::Reload reload = mRenderer.rebuildProgram();
    pending.compiled = Clock::now();
    pending.ok = reload.ok;
    mState.shaders.ok = reload.ok;
    mState.shaders.messages = toLog(reload.messages);
    reload.ok ? ++mState.shaders.reloads : ++mState.shaders.failures;
    for (const auto& m : mState.shaders.messages)
        if (m.severity == "error") pending.errors.push_back(m);
    mPendingLog = pending;
    mSceneStale = true;
    mState.statusLine = reload.ok ? "shaders reloaded" : "shader build failed: last good program kept";
    if (mRenderer.shaderFiles() != mWatchedFiles) {  // an #include was added or removed
        mWatchedFiles = mRenderer.shaderFiles();
        mWatcher->setFiles(mWatchedFiles);
    }
}

// [SECTION] editor: frame ------------------------------------------------------------------------
void Editor::drawFrame(const std::string& capturePath) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const glm::ivec2 oldViewport = mState.viewportSize;
    ui::Changes changes = ui::drawEditor(mState, mPanels);
    changes |= ui::applyShortcuts(mState, mPanels, mKeys);
    if (mState.viewportSize != oldViewport) changes.view = true;
    if (mOptions.spin) {
        ui::orbitCamera(mState.preset.camera, {-float(mState.viewportSize.x) / 360.0f, 0.0f}, mState.viewportSize);
        changes.view = true;
    }
    applyChanges(changes);
    ImGui::Render();

    if (mSceneStale) {
        mRenderer.render();
        mSceneStale = false;
    }
    const glm::ivec2 fb = framebufferSize();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb.x, fb.y);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.06f, 0.06f, 0.07f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const glm::ivec2 src = mRenderer.framebufferSize();
    const glm::ivec2 pos = mState.viewportPos;
    glNamedFramebufferReadBuffer(mRenderer.framebuffer(), GL_COLOR_ATTACHMENT0);
    // Window rows count from the bottom; the viewport's position from the top.
    glBlitNamedFramebuffer(mRenderer.framebuffer(), 0, 0, 0, src.x, src.y, pos.x, fb.y - pos.y - src.y,
                           pos.x + src.x, fb.y - pos.y, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!capturePath.empty())
        writeScreenshot(capturePath);
    else if (mPendingLog && mOptions.frames == 0 && !mOptions.screenshot.empty())
        writeScreenshot(mOptions.screenshot);  // live runs: the first frame after each reload
    mWindow.swapBuffers();

    if (mPendingLog) {
        glFinish();  // "drawn" = the frame with the new program has been executed
        const PendingReloadLog& p = *mPendingLog;
        const Clock::time_point drawn = Clock::now();
        log(fmt::format("reload {} event_ns={} confirmed_ns={} compiled_ns={} drawn_ns={} detect_ms={:.2f} "
                        "compile_ms={:.2f} total_ms={:.2f}",
                        p.ok ? "ok" : "failed", nsOf(p.event), nsOf(p.confirmed), nsOf(p.compiled), nsOf(drawn),
                        msBetween(p.event, p.compileStart), msBetween(p.compileStart, p.compiled),
                        msBetween(p.event, drawn)));
        for (const auto& m : p.errors) log("reload error: " + ui::formatLogMessage(m));
        mPendingLog.reset();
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
    if (r.reload) reloadShaders({});
    if (r.open) tryOpen(*r.open);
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
        if (mState.dirty && !scripted)
            mState.showQuitDialog = true;
        else
            quit = true;
    }
    if (r.screenshot) {
        const std::time_t now = std::time(nullptr);
        char stamp[32];
        std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
        drawFrame(fmt::format("plab-{}.png", stamp));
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
    std::vector<double> frameMs;  // scripted runs: wall time per frame (swap to swap)
    Clock::time_point frameStart = Clock::now();
    while (!quit) {
        const bool scripted = mOptions.frames > 0;
        GlfwWindow::waitEvents(scripted || framesToDraw > 0 ? 0.0 : 0.25);
        if (gSignalled) break;
        if (mWindow.eventCount() != seenEvents) {
            seenEvents = mWindow.eventCount();
            framesToDraw = kFramesAfterEvent;
        }
        if (auto changes = mWatcher->takeChanges(); !changes.empty()) {
            reloadShaders(changes);
            framesToDraw = std::max(framesToDraw, 1);
        }
        if (auto dropped = mWindow.takeDroppedPaths(); !dropped.empty()) {
            tryOpen(dropped.back());
            framesToDraw = kFramesAfterEvent;
        }
        if (mWindow.closeRequested()) {
            mWindow.clearCloseRequest();
            mState.requests.quit = true;
            framesToDraw = kFramesAfterEvent;
        }
        if (scripted || framesToDraw > 0) {
            const bool last = scripted && framesDrawn + 1 >= mOptions.frames;
            drawFrame(last ? mOptions.screenshot : std::string());
            ++framesDrawn;
            if (idleStart) ++idleFrames;
            framesToDraw = std::max(framesToDraw - 1, 0);
            handleRequests(quit);
            if (last) {
                quit = true;
                if (!mOptions.saveAs.empty() && !save(mOptions.saveAs)) {
                    fmt::print(stderr, "plab edit: {}\n", mState.statusLine);
                    return kExitFailure;
                }
            }
            if (scripted) frameMs.push_back(msBetween(frameStart, Clock::now()));
            frameStart = Clock::now();
            if (!ready) {
                ready = true;
                log(fmt::format("editor ready: pid={} watching {} files ({})", ::getpid(), mWatchedFiles.size(),
                                mWatcher->polling() ? "polling" : "inotify"));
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
    if (frameMs.size() > 2) {
        frameMs.erase(frameMs.begin(), frameMs.begin() + 2);  // start-up: first scene, first upload
        std::sort(frameMs.begin(), frameMs.end());
        log(fmt::format("frames {} median_ms={:.2f} p90_ms={:.2f} viewport {}x{}", frameMs.size(),
                        frameMs[frameMs.size() / 2], frameMs[frameMs.size() * 9 / 10], mState.viewportSize.x,
                        mState.viewportSize.y));
    }
    return kExitOk;
}

int runEdit(const EditOptions& options, const GlobalOptions& global) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland)) {
        fmt::print(stderr, "plab edit: no display (DISPLAY is unset); use `plab render PRESET -o OUT.png`\n");
        return kExitFailure;
    }
    if (options.frames < 0) throw UsageError("--frames must be >= 0");
    if (options.idleTestSeconds < 0.0 || options.idleTestSeconds > 3600.0)
        throw UsageError("--idle-test must be in [0, 3600] seconds");
    LoadedScene scene = loadScene(options.preset.empty() ? defaultPresetPath() : options.preset);
    std::unique_ptr<Editor> editor;
    try {
        editor = std::make_unique<Editor>(options, global, std::move(scene));
    } catch (const ContextError& e) {
        fmt::print(stderr, "plab edit: {}\n", e.what());
        return kExitFailure;
    }
    struct sigaction action {};
    action.sa_handler = onQuitSignal;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return editor->run();
}

}  // namespace

// [SECTION] registration -------------------------------------------------------------------------
void registerEdit(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<EditOptions>();
    CLI::App* sub = app.add_subcommand("edit", "The live editor (GLFW window; needs a display)");
    sub->add_option("preset", opts->preset, "Preset to open (default: presets/default.json)");
    sub->add_option("--frames", opts->frames, "Draw N frames (continuously), then exit");
    sub->add_option("--screenshot", opts->screenshot,
                    "Save the last frame (whole window) to this PNG; without --frames, the first frame after each "
                    "shader reload");
    sub->add_option("--window", opts->window, "Window size WIDTHxHEIGHT (default 1280x720)");
    sub->add_option("--idle-test", opts->idleTestSeconds,
                    "Stay idle for SECONDS after start-up, print `frames drawn: N` (frames drawn meanwhile), exit");
    sub->add_flag("--log-reloads", opts->logReloads, "Print shader reload events (steady-clock ns) to stdout");
    sub->add_option("--save-as", opts->saveAs, "With --frames: save the preset to this file after the last frame");
    sub->add_flag("--spin", opts->spin, "Turn the camera 1 degree a frame (with --frames: frame timing)");
    sub->add_flag("--watch-polling", opts->watchPolling, "Watch shaders by polling mtime+size instead of inotify");
    sub->callback([opts, &global, &exitCode] { exitCode = runEdit(*opts, global); });
}

}  // namespace plab::cli
