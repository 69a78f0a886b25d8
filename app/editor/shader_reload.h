// Hot reload, one part of the editor (app/editor/editor.cpp wires it): the shader files watched, a
// save's program tried in a child process before it draws (the warm trial, platform/warm_trial.h,
// or a `plab render` per save, platform/frame_trial.h), built, adopted or refused, and the reload's
// timing line. It knows the editor only through ReloadHost, so it reads (and can be tested) alone.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "core/preset.h"
#include "platform/file_watcher.h"
#include "gl/shader_source.h"  // CompileMessage
#include "ui/editor_state.h"    // ui::LogMessage

namespace plab {
class Renderer;
class FrameTrial;
class WarmTrial;
}  // namespace plab

namespace plab::editor {

// The compiler's messages as the log panel and the shader editor show them.
std::vector<ui::LogMessage> toLog(const std::vector<CompileMessage>& messages);

// The warm trial's first frame of a new program: at most this linear scale of the viewport.
inline constexpr float kFirstShaderFrameScale = 0.25f;
// The warm trial's child loads a new scene once it has stayed the same this long.
inline constexpr double kPrepareQuietSeconds = 0.5;

// What hot reload needs of the editor.
class ReloadHost {
public:
    virtual ~ReloadHost() = default;
    virtual Renderer& renderer() = 0;
    // The view the next scene frame draws (the fallback technique while a structure builds), at the
    // viewport's full size; and the document's own view (the spawn trial's).
    virtual Preset drawnView() = 0;
    virtual Preset documentView() = 0;
    virtual float interactiveScale() const = 0;   // the frame governor's (core/frame_budget.h)
    virtual uint64_t sceneGeneration() const = 0;  // bumped with every new scene (maps, mesh, wrap)
    virtual bool sceneDrawn() const = 0;           // a scene frame was drawn: the viewport's size is known
    virtual void logLine(const std::string& line) = 0;
    virtual void statusLine(const std::string& text) = 0;
    // A build's or refusal's outcome: shown (shader status, markers, status line), counted
    // (ok: a reload, else a failure), and the scene drawn again.
    virtual void showShaderStatus(bool ok, const std::vector<ui::LogMessage>& messages, const std::string& status) = 0;
    virtual void newProgram() = 0;  // a new program draws: what was measured of the old one goes
    virtual void watchedFilesChanged(const std::vector<std::string>& files) = 0;
};

struct ReloadOptions {
    double frameLimitSeconds = 2.0;  // 0: no trial
    bool warm = true;                // the warm trial, else a `plab render` per save
    bool watchPolling = false;       // FileWatcherOptions::forcePolling
    std::function<void()> wake;      // called from the watcher's thread when a change is due
};

class ShaderReload {
public:
    // Watches the renderer's current shader files.
    ShaderReload(ReloadHost& host, ReloadOptions options);
    ~ShaderReload();
    ShaderReload(const ShaderReload&) = delete;
    ShaderReload& operator=(const ShaderReload&) = delete;

    // The watcher's confirmed changes since the last call (the caller shows them to the shader
    // editor first), then reload(changes); reload({}) is F5's.
    std::vector<FileChange> takeChanges();
    void reload(const std::vector<FileChange>& changes);
    // Once a loop: a trial's answer taken (true: something to draw), and the warm trial's child
    // started or told a new scene when nothing is in flight.
    bool poll();
    void prepare();

    bool trialPending() const { return mPendingTrial.has_value(); }
    bool warmTrial() const { return mWarm != nullptr; }
    // While the warm trial tries the full frame of an adopted program: the only size it may draw
    // (and its scale); nullopt otherwise.
    const std::optional<std::pair<glm::ivec2, float>>& pin() const { return mTrialPin; }
    const std::vector<std::string>& watchedFiles() const { return mWatchedFiles; }
    bool watcherPolling() const { return mWatcher->polling(); }

    // A reload's result waits for the frame that shows it: then its timing line (and its errors'
    // lines) are the log's.
    bool resultPending() const { return mPendingLog.has_value(); }
    std::vector<std::string> finishResult(std::chrono::steady_clock::time_point drawn);

private:
    using Clock = std::chrono::steady_clock;
    struct PendingReloadLog {
        bool ok = false;
        Clock::time_point event, confirmed, compileStart, compiled;
        double trialMs = 0.0;  // the frame trial before the build (0: none)
        // Of compileStart..compiled, llvmpipe's code generation (the warm trial's candidate is
        // warmed up by an empty draw; without it the first frame generates the code).
        double codegenMs = 0.0;
        bool trialBeside = false;  // the warm trial: tried while the build ran, not before it
        std::vector<ui::LogMessage> errors;
    };
    // A save being tried: the rebuilt program draws the current view in a child process before it
    // may replace the last good one, so a shader loop that does not end cannot hold the editor.
    struct PendingTrial {
        PendingReloadLog timing;         // the file events tried (a superseded trial's included)
        std::vector<std::string> files;  // the changed files as named in messages
        std::vector<std::pair<std::string, std::optional<uint64_t>>> sources;  // content as tried
        glm::ivec2 size{0};
        // The warm trial: the sizes tried (the frame the editor draws next, then the full one),
        // that scale, and whether the candidate (built here meanwhile) already draws.
        std::vector<glm::ivec2> sizes;
        float scale = 1.0f;
        bool adopted = false;
        bool warmDeferred = false;  // the candidate's code waits for the child's vertex stage
    };
    void startTrial(PendingTrial trial);
    void startWarmTrial(PendingTrial trial);
    bool pollSpawnTrial();
    bool pollWarmTrial();
    void refuseProgram(const PendingTrial& trial, const std::string& why);
    void rebuildProgram(PendingReloadLog pending);
    void followIncludes();  // an #include added or removed: the watcher follows the renderer's files
    void showAdopted(PendingReloadLog timing);  // the candidate draws now: shown, logged at its frame

    ReloadHost& mHost;
    ReloadOptions mOptions;
    std::vector<std::string> mWatchedFiles;
    std::unique_ptr<FileWatcher> mWatcher;
    std::optional<PendingReloadLog> mPendingLog;  // printed once a frame with the result is drawn
    std::unique_ptr<FrameTrial> mTrial;
    std::unique_ptr<WarmTrial> mWarm;
    std::optional<PendingTrial> mPendingTrial;
    std::optional<uint64_t> mWarmScene;  // the scene generation the warm trial was last sent
    std::optional<uint64_t> mSeenScene;  // the generation prepare() last saw, and since when
    Clock::time_point mSeenSceneAt;
    bool mLastTimedOut = false;  // the warm trial's last request missed its limit
    std::optional<std::pair<glm::ivec2, float>> mTrialPin;
    bool mLastBuildOk = true;
};

}  // namespace plab::editor
