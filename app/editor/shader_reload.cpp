// Hot reload (editor/shader_reload.h): the watcher, the trials and the build, moved out of the
// editor's main class; the editor is reached only through ReloadHost.
#include "editor/shader_reload.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "core/frame_budget.h"
#include "gl/renderer.h"
#include "io/atomic_file.h"
#include "io/preset_io.h"
#include "platform/frame_trial.h"
#include "platform/warm_trial.h"

namespace plab::editor {

namespace {
using Clock = std::chrono::steady_clock;

int64_t nsOf(Clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}
double msBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}
// A changed shader file as messages name it: relative to the working directory when it is under
// it (shaders/techniques/march.glsl), else absolute.
std::string changedFileName(const std::string& path) {
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(path, ec).lexically_normal();
    const std::filesystem::path rel = abs.lexically_relative(std::filesystem::current_path(ec));
    if (!ec && !rel.empty() && *rel.begin() != "..") return rel.string();
    return abs.string();
}

}  // namespace

std::vector<ui::LogMessage> toLog(const std::vector<CompileMessage>& messages) {
    std::vector<ui::LogMessage> out;
    for (const auto& m : messages) out.push_back({m.file, m.line, m.severity, m.text});
    return out;
}

ShaderReload::ShaderReload(ReloadHost& host, ReloadOptions options) : mHost(host), mOptions(std::move(options)) {
    FileWatcherOptions watch;
    watch.forcePolling = mOptions.watchPolling;
    mWatchedFiles = mHost.renderer().shaderFiles();
    mWatcher = std::make_unique<FileWatcher>(mWatchedFiles, mOptions.wake, watch);
}

ShaderReload::~ShaderReload() = default;

std::vector<FileChange> ShaderReload::takeChanges() { return mWatcher->takeChanges(); }

bool ShaderReload::poll() { return mOptions.warm ? pollWarmTrial() : pollSpawnTrial(); }

void ShaderReload::showAdopted(PendingReloadLog timing) {
    timing.ok = true;
    mPendingLog = timing;
    mHost.newProgram();
    mHost.showShaderStatus(true, {}, "shaders reloaded");
    followIncludes();
}

void ShaderReload::followIncludes() {
    if (mHost.renderer().shaderFiles() == mWatchedFiles) return;
    mWatchedFiles = mHost.renderer().shaderFiles();
    mWatcher->setFiles(mWatchedFiles);
    mHost.watchedFilesChanged(mWatchedFiles);
}

std::vector<std::string> ShaderReload::finishResult(Clock::time_point drawn) {
    std::vector<std::string> lines;
    if (!mPendingLog) return lines;
    const PendingReloadLog& p = *mPendingLog;
    lines.push_back(fmt::format("reload {} event_ns={} confirmed_ns={} compiled_ns={} drawn_ns={} detect_ms={:.2f} "
                                "compile_ms={:.2f} codegen_ms={:.2f} total_ms={:.2f} trial_ms={:.0f}",
                                p.ok ? "ok" : "failed", nsOf(p.event), nsOf(p.confirmed), nsOf(p.compiled), nsOf(drawn),
                                msBetween(p.event, p.compileStart) - (p.trialBeside ? 0.0 : p.trialMs),
                                msBetween(p.compileStart, p.compiled) - p.codegenMs, p.codegenMs,
                                msBetween(p.event, drawn), p.trialMs));
    for (const auto& m : p.errors) lines.push_back("reload error: " + ui::formatLogMessage(m));
    mPendingLog.reset();
    return lines;
}

// Shader files changed (or F5): the rebuilt program is tried first when a frame limit is set, else
// built at once. A change while a trial runs supersedes it; the trial then covers both changes.
void ShaderReload::reload(const std::vector<FileChange>& changes) {
    PendingTrial trial;
    PendingReloadLog& pending = trial.timing;
    pending.event = pending.confirmed = Clock::now();  // on demand: no file event
    if (mPendingTrial && !mPendingTrial->adopted) {  // superseded before it showed: it counts from its save
        pending.event = mPendingTrial->timing.event;
        pending.confirmed = mPendingTrial->timing.confirmed;
        trial.files = mPendingTrial->files;
    }
    for (const auto& c : changes) {
        pending.event = std::min(pending.event, c.firstEvent);
        pending.confirmed = std::min(pending.confirmed, c.confirmed);
        const std::string name = changedFileName(c.path);
        if (std::find(trial.files.begin(), trial.files.end(), name) == trial.files.end()) trial.files.push_back(name);
    }
    if (!(mOptions.frameLimitSeconds > 0.0)) {
        rebuildProgram(pending);
        return;
    }
    if (mOptions.warm)
        startWarmTrial(std::move(trial));
    else
        startTrial(std::move(trial));
}

// The warm trial (platform/warm_trial.h): the child is asked for the frame this editor draws next
// (the governor's reduced size: a changed program is drawn as a change is) and then the full one,
// and meanwhile the same program is compiled here as a candidate that does not draw yet. Once the
// child has passed the first frame the candidate draws, at that size only, until the full frame
// has passed too (then it settles as usual) or has not (then the last good program draws again).
// A build that fails here is listed at once, as without a trial; the child's answer is not awaited.
void ShaderReload::startWarmTrial(PendingTrial trial) {
    trial.timing.compileStart = Clock::now();
    trial.timing.trialBeside = true;
    trial.sources.clear();
    trial.adopted = false;
    if (mTrialPin) {  // a newer save while the full frame of the last one was tried: back to good
        mHost.renderer().revertProgram();
        mTrialPin.reset();
    }
    const Preset view = mHost.drawnView();
    trial.size = view.renderSize;
    // The first frame of a new program is drawn twice before it shows (the child's, then this
    // editor's): at most kFirstShaderFrameScale of the governor's, the full frame once it settles.
    trial.scale = std::min(mHost.interactiveScale(), kFirstShaderFrameScale);
    const glm::ivec2 first = scaledSize(view.renderSize, trial.scale);
    trial.sizes = {first};
    if (first != view.renderSize) trial.sizes.push_back(view.renderSize);
    try {
        if (!mWarm) mWarm = std::make_unique<WarmTrial>(mHost.renderer().shaderDir());
        writeFileAtomically(mWarm->presetPath(), presetToJson(view, mWarm->presetPath()));
        WarmTrialRequest request;
        request.scene = mHost.sceneGeneration();
        for (const glm::ivec2& s : trial.sizes) request.sizes.emplace_back(s.x, s.y);
        request.timeLimitSeconds = mOptions.frameLimitSeconds;
        mWarm->start(request);
        mWarmScene = mHost.sceneGeneration();
    } catch (const std::exception& e) {  // no trial possible (no temporary directory): build as before
        mHost.logLine(fmt::format("trial unavailable: {}", e.what()));
        mPendingTrial.reset();
        rebuildProgram(trial.timing);
        return;
    }
    mHost.logLine(fmt::format("trial started pid={} size {}x{} then {}x{} limit_s={:g} scene={} spawns={}", mWarm->pid(),
                    trial.sizes.front().x, trial.sizes.front().y, trial.sizes.back().x, trial.sizes.back().y,
                    mOptions.frameLimitSeconds, mHost.sceneGeneration(), mWarm->spawnCount()));
    for (const std::string& f : mHost.renderer().shaderFiles()) trial.sources.emplace_back(f, hashFile(f));
    // The child compiles the same program meanwhile. The candidate's code is generated at once
    // (an empty draw, beside the child's) unless a vertex-stage file changed: an empty draw still
    // runs the vertex stage, so that waits until the child has drawn it ("built").
    bool vertexChanged = trial.files.empty();  // F5: anything may have changed
    for (const std::string& f : mHost.renderer().vertexShaderFiles())
        if (std::find(trial.files.begin(), trial.files.end(), changedFileName(f)) != trial.files.end())
            vertexChanged = true;
    trial.warmDeferred = vertexChanged;
    const Renderer::Reload build = mHost.renderer().buildCandidate(!vertexChanged);
    trial.timing.compiled = Clock::now();
    trial.timing.codegenMs = build.codegenMs;
    if (!build.ok) {  // listed at its file:line now; the last good program keeps drawing
        mPendingTrial.reset();
        PendingReloadLog pending = trial.timing;
        pending.ok = false;
        const std::vector<ui::LogMessage> messages = toLog(build.messages);
        for (const auto& m : messages)
            if (m.severity == "error") pending.errors.push_back(m);
        mPendingLog = pending;
        mHost.showShaderStatus(false, messages, "shader build failed: last good program kept");
        return;
    }
    mHost.statusLine(fmt::format("trying the new shaders: a {}x{} frame must finish within {:g} s",
                                 trial.sizes.front().x, trial.sizes.front().y, mOptions.frameLimitSeconds));
    mPendingTrial = std::move(trial);
}

// Before the first save and after a new scene, with no trial in flight: the warm trial's child is
// started (or told the new scene) and loads the maps and structures while nothing waits for it.
void ShaderReload::prepare() {
    // After the first scene frame, so the viewport's size (the frame tried) is known, and once the
    // scene has stayed the same for kPrepareQuietSeconds (a generator slider dragged makes a new
    // scene a frame: the child loads the last one, not each).
    if (!mOptions.warm || !(mOptions.frameLimitSeconds > 0.0) || mPendingTrial ||
        mWarmScene == mHost.sceneGeneration() || !mHost.sceneDrawn())
        return;
    const Clock::time_point now = Clock::now();
    if (mSeenScene != mHost.sceneGeneration()) {
        mSeenScene = mHost.sceneGeneration();
        mSeenSceneAt = now;
    }
    if (std::chrono::duration<double>(now - mSeenSceneAt).count() < kPrepareQuietSeconds) return;
    try {
        if (!mWarm) mWarm = std::make_unique<WarmTrial>(mHost.renderer().shaderDir());
        const Preset view = mHost.drawnView();
        writeFileAtomically(mWarm->presetPath(), presetToJson(view, mWarm->presetPath()));
        WarmTrialRequest request;
        request.scene = mHost.sceneGeneration();
        // One full frame of the program the editor draws now: the child's targets are allocated
        // and llvmpipe's draw path started before the first save needs them. After a frame that
        // missed its limit the files on disk may still loop: the new child only loads the scene
        // and builds the program (no fragment runs), so the next save finds it warm.
        if (!mLastTimedOut) request.sizes = {{view.renderSize.x, view.renderSize.y}};
        request.timeLimitSeconds = mOptions.frameLimitSeconds;
        mWarm->start(request);
        mHost.logLine(fmt::format("trial prepared pid={} size {}x{} scene={} spawns={}", mWarm->pid(), view.renderSize.x,
                        view.renderSize.y, mHost.sceneGeneration(), mWarm->spawnCount()));
    } catch (const std::exception& e) {
        mHost.logLine(fmt::format("trial unavailable: {}", e.what()));
    }
    mWarmScene = mHost.sceneGeneration();
}

// Once a frame: true when something changed that must be drawn (the candidate adopted, or the
// last good program back).
bool ShaderReload::pollWarmTrial() {
    if (!mPendingTrial) {
        if (mWarm) mWarm->poll();  // a preparation's answers: read, nothing to do
        return false;
    }
    PendingTrial& trial = *mPendingTrial;
    const WarmTrial::State state = mWarm->poll();
    if (trial.warmDeferred && mWarm->built()) {  // the child ran the vertex stage: warm ours now
        trial.warmDeferred = false;
        trial.timing.codegenMs += mHost.renderer().warmCandidate();
    }
    const bool firstPassed = mWarm->passedFrames() >= 1 || state == WarmTrial::State::Passed;
    // Adopted only while the trial stands: a full frame that failed in the same poll refuses it.
    const bool stands = state == WarmTrial::State::Running || state == WarmTrial::State::Passed;
    if (!trial.adopted && firstPassed && stands && !trial.warmDeferred) {
        for (const auto& [file, hash] : trial.sources)
            if (hashFile(file) != hash) {  // changed while tried: what is on disk now is tried
                mHost.renderer().dropCandidate();
                PendingTrial again = std::move(trial);
                mPendingTrial.reset();
                startWarmTrial(std::move(again));
                return false;
            }
        trial.timing.trialMs = mWarm->elapsedSeconds() * 1000.0;
        mHost.logLine(fmt::format("trial passed {}x{} pid={} trial_ms={:.0f}", trial.sizes.front().x, trial.sizes.front().y,
                        mWarm->pid(), trial.timing.trialMs));
        if (!mHost.renderer().adoptCandidate()) {  // the variant changed since: that one is tried
            PendingTrial again = std::move(trial);
            mPendingTrial.reset();
            startWarmTrial(std::move(again));
            return false;
        }
        trial.adopted = true;
        showAdopted(trial.timing);
        if (state != WarmTrial::State::Passed) {
            mTrialPin = std::make_pair(trial.sizes.front(), trial.scale);
            return true;
        }
    }
    if (state == WarmTrial::State::Running) return false;  // the adopted frame was asked for above
    PendingTrial done = std::move(trial);
    mPendingTrial.reset();
    mTrialPin.reset();
    switch (state) {
        case WarmTrial::State::Passed:
            mLastTimedOut = false;
            mHost.logLine(fmt::format("trial passed {}x{} pid={} trial_ms={:.0f} spawns={}", done.sizes.back().x,
                            done.sizes.back().y, mWarm->pid(), mWarm->elapsedSeconds() * 1000.0,
                            mWarm->spawnCount()));
            return true;  // the full resolution may follow now
        case WarmTrial::State::Failed:
            mHost.logLine(fmt::format("trial failed pid={}: {}", mWarm->pid(), mWarm->message()));
            if (mWarm->signal() == 0 && !done.adopted) {
                // The child could not build or load what this editor built: the candidate draws
                // (as a build without a trial would), the reason logged.
                if (mHost.renderer().adoptCandidate()) {
                    showAdopted(done.timing);
                } else {
                    rebuildProgram(done.timing);
                }
                return true;
            }
            if (done.adopted) mHost.renderer().revertProgram(); else mHost.renderer().dropCandidate();
            refuseProgram(done, mWarm->signal() != 0
                                    ? fmt::format("the new program crashed the frame trial ({})", mWarm->message())
                                    : mWarm->message());
            return true;
        case WarmTrial::State::TimedOut: {
            mLastTimedOut = true;
            mWarmScene.reset();  // prepare() starts the next child now, not at the next save
            mHost.logLine(fmt::format("trial timed out pid={} trial_ms={:.0f} spawns={}", mWarm->pid(),
                            mWarm->elapsedSeconds() * 1000.0, mWarm->spawnCount()));
            const glm::ivec2 size = done.sizes[size_t(std::min<int>(mWarm->passedFrames(), int(done.sizes.size()) - 1))];
            if (done.adopted) mHost.renderer().revertProgram(); else mHost.renderer().dropCandidate();
            refuseProgram(done, fmt::format("the new program did not finish a {}x{} frame within {:g} s", size.x,
                                            size.y, mOptions.frameLimitSeconds));
            return true;
        }
        default: return false;
    }
}

void ShaderReload::startTrial(PendingTrial trial) {
    trial.timing.compileStart = Clock::now();
    trial.sources.clear();
    for (const std::string& f : mHost.renderer().shaderFiles()) trial.sources.emplace_back(f, hashFile(f));
    const Preset view = mHost.documentView();
    trial.size = view.renderSize;
    try {
        if (!mTrial) mTrial = std::make_unique<FrameTrial>();
        writeFileAtomically(mTrial->presetPath(), presetToJson(view, mTrial->presetPath()));
        FrameTrialRequest request;
        request.presetFile = mTrial->presetPath();
        request.shaderDir = mHost.renderer().shaderDir();
        request.width = view.renderSize.x;
        request.height = view.renderSize.y;
        request.timeLimitSeconds = mOptions.frameLimitSeconds;
        mTrial->start(request);
    } catch (const std::exception& e) {  // no trial possible (no temporary directory): build as before
        mHost.logLine(fmt::format("trial unavailable: {}", e.what()));
        mPendingTrial.reset();
        rebuildProgram(trial.timing);
        return;
    }
    mHost.logLine(fmt::format("trial started pid={} size {}x{} limit_s={:g}", mTrial->pid(), trial.size.x, trial.size.y,
                    mOptions.frameLimitSeconds));
    mHost.statusLine(fmt::format("trying the new shaders: a {}x{} frame must finish within {:g} s", trial.size.x,
                                 trial.size.y, mOptions.frameLimitSeconds));
    mPendingTrial = std::move(trial);
}

// Once a frame: true when the trial ended (something to draw). Passed: the program is rebuilt as
// before (unless the files changed meanwhile: then what is on disk now is tried). Failed with an
// exit status: rebuilt too, so compile errors are listed at their file:line exactly as without a
// trial (the build fails and keeps the last good program). Timed out or crashed: refused.
bool ShaderReload::pollSpawnTrial() {
    if (!mPendingTrial || mTrial->poll() == FrameTrial::State::Running) return false;
    PendingTrial trial = std::move(*mPendingTrial);
    mPendingTrial.reset();
    trial.timing.trialMs = mTrial->elapsedSeconds() * 1000.0;
    mHost.logLine(fmt::format("trial {} pid={} trial_ms={:.0f}", frameTrialStateName(mTrial->state()), mTrial->pid(),
                    trial.timing.trialMs));
    switch (mTrial->state()) {
        case FrameTrial::State::Passed:
            for (const auto& [file, hash] : trial.sources)
                if (hashFile(file) != hash) {
                    startTrial(std::move(trial));
                    return false;
                }
            rebuildProgram(trial.timing);
            break;
        case FrameTrial::State::Failed:
            if (mTrial->signal() != 0) {
                refuseProgram(trial, fmt::format("the new program crashed the {}x{} frame trial ({})", trial.size.x,
                                                 trial.size.y, mTrial->message()));
            } else {
                rebuildProgram(trial.timing);
                if (mLastBuildOk)  // built here though the trial failed: say why it did
                    mHost.logLine("trial failed: " + mTrial->message());
            }
            break;
        case FrameTrial::State::TimedOut:
            refuseProgram(trial, fmt::format("the new program did not finish a {}x{} frame within {:g} s",
                                             trial.size.x, trial.size.y, mOptions.frameLimitSeconds));
            break;
        default: break;
    }
    return true;
}

// The last good program keeps drawing; the failure is listed as a build failure is.
void ShaderReload::refuseProgram(const PendingTrial& trial, const std::string& why) {
    std::string files;
    for (const std::string& f : trial.files) files += (files.empty() ? "" : ", ") + f;
    if (files.empty()) files = "the shaders";
    const ui::LogMessage message{"", 0, "error", fmt::format("{}: {}; last good program kept", files, why)};
    PendingReloadLog pending = trial.timing;
    if (!(pending.compiled > pending.compileStart)) {  // nothing built here (the spawn trial's refusal)
        pending.compileStart = pending.compiled = Clock::now();
        pending.codegenMs = 0.0;
    }
    pending.ok = false;
    pending.errors = {message};
    mPendingLog = pending;
    mHost.showShaderStatus(false, {message}, message.text);
}

// Rebuilds the current variant; the renderer keeps the last good program on failure.
void ShaderReload::rebuildProgram(PendingReloadLog pending) {
    pending.compileStart = Clock::now();
    const Renderer::Reload reload = mHost.renderer().rebuildProgram();
    mHost.newProgram();  // a new program: new stats
    pending.compiled = Clock::now();
    pending.ok = reload.ok;
    mLastBuildOk = reload.ok;
    const std::vector<ui::LogMessage> messages = toLog(reload.messages);
    for (const auto& m : messages)
        if (m.severity == "error") pending.errors.push_back(m);
    mPendingLog = pending;
    mHost.showShaderStatus(reload.ok, messages, reload.ok ? "shaders reloaded" : "shader build failed: last good program kept");
    followIncludes();
}


}  // namespace plab::editor
